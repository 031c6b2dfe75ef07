# interpose::wire: the protobuf schemas of ../../proto, generated into the build
# tree, and what both server and client need on top of them: framing, database
# conversion and hashing, parameter quantization.
set(_proto_dir ${PROJECT_SOURCE_DIR}/proto)
set(_protos ${_proto_dir}/database.proto ${_proto_dir}/protocol.proto)

add_library(interpose_wire
  ${_protos}
  src/framing.cpp
  src/database_codec.cpp
  src/digest.cpp
  src/quantize.cpp
)
add_library(interpose::wire ALIAS interpose_wire)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${_gen_dir})
protobuf_generate(TARGET interpose_wire LANGUAGE cpp APPEND_PATH
  IMPORT_DIRS ${_proto_dir}
  PROTOC_OUT_DIR ${_gen_dir})
target_include_directories(interpose_wire PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  $<BUILD_INTERFACE:${_gen_dir}>)
# Generated code is not ours to warn about.
target_include_directories(interpose_wire SYSTEM PUBLIC ${_gen_dir})
target_link_libraries(interpose_wire PUBLIC interpose::motion protobuf::libprotobuf PRIVATE OpenSSL::Crypto)
