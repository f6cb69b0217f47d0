# Copies the .proto files to STAGE with their imports moved under
# skeletonlab/_proto/, so that the generated Python modules form the private
# subpackage skeletonlab._proto.v1 (the proto package stays skeletonlab.v1).
# Usage: cmake -DSRC=... -DSTAGE=... -DPROTOS="a.proto;b.proto" -P stage_python.cmake
foreach(p ${PROTOS})
  file(READ ${SRC}/${p} text)
  string(REPLACE "import \"skeletonlab/v1/" "import \"skeletonlab/_proto/v1/" text "${text}")
  string(REPLACE "skeletonlab/v1/" "skeletonlab/_proto/v1/" rel ${p})
  file(WRITE ${STAGE}/${rel} "${text}")
endforeach()
