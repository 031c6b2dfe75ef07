# BVH (Biovision hierarchy) motion capture import and export: a fast parser
# into a raw clip, conversion to the motion core (skeleton + absolute poses),
# and export of any skeleton and pose sequence. Offline code (builders, tools).
add_library(interpose_bvh
  src/parse.cpp
  src/convert.cpp
  src/export.cpp
  src/discontinuity.cpp
)
add_library(interpose::bvh ALIAS interpose_bvh)
target_include_directories(interpose_bvh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_bvh PUBLIC interpose::motion)
