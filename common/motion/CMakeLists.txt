add_library(interpose_motion
  src/math.cpp
  src/skeleton.cpp
  src/pose.cpp
  src/kinematics.cpp
  src/grid.cpp
  src/pyramid.cpp
  src/sample_lookup.cpp
  src/database.cpp
  src/tracker_figure.cpp
)
add_library(interpose::motion ALIAS interpose_motion)
target_include_directories(interpose_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_motion PUBLIC glm::glm)
# sqrt must map to the vector instruction (no errno side path) in the pyramid.
set_source_files_properties(src/pyramid.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Wno-psabi")
