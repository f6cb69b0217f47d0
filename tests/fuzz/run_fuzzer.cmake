# Runs one fuzz target for a bounded time:
#   cmake -DFUZZER=BINARY -DSEEDS=DIR -DWORK=DIR -DSECONDS=N -P run_fuzzer.cmake
# The seeds are read, never written: new inputs go to WORK/corpus, and a crash
# is kept as WORK/crash-* (its path is printed). Fails when the target finds a
# crash, a leak, undefined behaviour or a broken reader contract.
foreach(v FUZZER SEEDS WORK SECONDS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_fuzzer.cmake needs -D${v}=...")
  endif()
endforeach()
if(NOT EXISTS ${FUZZER})
  message(FATAL_ERROR "${FUZZER} is not built: build the skeletonlab_fuzz_build target "
                      "(part of the default build when clang++ and libFuzzer are installed)")
endif()
file(MAKE_DIRECTORY ${WORK}/corpus)
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -max_len=65536 -timeout=30 -rss_limit_mb=2048
          -print_final_stats=1 -artifact_prefix=${WORK}/ ${WORK}/corpus ${SEEDS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB artifacts ${WORK}/crash-* ${WORK}/leak-* ${WORK}/timeout-* ${WORK}/oom-*)
  list(JOIN artifacts " " artifacts)
  message(FATAL_ERROR "${FUZZER} failed (${rc}); reproduce with: ${FUZZER} ${artifacts}")
endif()
