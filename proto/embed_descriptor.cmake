# Writes the FileDescriptorSet DESC (protoc --include_source_info output) as
# a C++ array (CXX), so that the programs can read the .proto files' comments
# at run time (the Python package's copy: client/python/generate_proto.py).
# Usage: cmake -DDESC=api.desc -DCXX=out.cc -P embed_descriptor.cmake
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
