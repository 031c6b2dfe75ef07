# Runtime motion synthesis (paper sections 4-5): interpolation window and
# duration for a parameter vector, the pose at any time, whole motions at any
# frame rate, and gait playback. Depends only on the motion core.
add_library(interpose_synthesis
  src/motion_window.cpp
  src/motion_synthesis.cpp
  src/gait_playback.cpp
)
add_library(interpose::synthesis ALIAS interpose_synthesis)
target_include_directories(interpose_synthesis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_synthesis PUBLIC interpose::motion)
# Includes the motion core's pyramid kernel (interpose/motion/detail/pyramid_kernel.h):
# sqrt must map to the vector instruction (no errno side path), and 8-float
# vectors pass between force-inlined functions.
set_source_files_properties(src/motion_synthesis.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Wno-psabi")
