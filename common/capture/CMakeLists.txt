# Offline: parameterized gaits from real motion capture (BVH takes analysed
# for speed / turn rate / slope, messy frames trimmed or rejected, gridded by
# the motions gait builder). Never linked by runtime code.
add_library(interpose_capture
  src/capture_clip.cpp
  src/capture_gait.cpp
)
add_library(interpose::capture ALIAS interpose_capture)
target_include_directories(interpose_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_capture PUBLIC interpose::bvh interpose::motions interpose::synthesis)
