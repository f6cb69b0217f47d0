# Writes the FileDescriptorSet DESC (protoc --include_source_info output) as
# a C++ array (CXX) and as a Python module (PY, optional), so that the
# programs can read the .proto files' comments at run time.
# Usage: cmake -DDESC=api.desc -DCXX=out.cc [-DPY=out.py] -P embed_descriptor.cmake
file(READ ${DESC} hex HEX)
string(LENGTH "${hex}" n)
math(EXPR size "${n} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "((0x..,){32})" "\\1\n" bytes "${bytes}")
file(WRITE ${CXX}
  "// Generated from the .proto files by embed_descriptor.cmake.\n"
  "extern const unsigned char kSkeletonlabApiDescriptorSet[];\n"
  "extern const unsigned long kSkeletonlabApiDescriptorSetSize;\n"
  "const unsigned char kSkeletonlabApiDescriptorSet[] = {\n${bytes}\n0};\n"
  "const unsigned long kSkeletonlabApiDescriptorSetSize = ${size};\n")
if(PY)
  get_filename_component(dir ${PY} DIRECTORY)
  file(MAKE_DIRECTORY ${dir})
  file(WRITE ${PY}
    "# Generated from the .proto files by embed_descriptor.cmake: their\n"
    "# FileDescriptorSet with comments, read by skeletonlab.catalog.\n"
    "DESCRIPTOR_SET = bytes.fromhex(\"${hex}\")\n")
endif()
