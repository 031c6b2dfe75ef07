# Offline motion builders (paper sections 4-5 pre-processing): clips, uniform
# time resampling, cycle detection from foot contacts, loop blending, the gait
# grid builder, and the synthetic walker. Never linked by runtime code.
add_library(interpose_motions
  src/clip.cpp
  src/gait_builder.cpp
  src/synthetic_walker.cpp
)
add_library(interpose::motions ALIAS interpose_motions)
target_include_directories(interpose_motions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_motions PUBLIC interpose::motion)
