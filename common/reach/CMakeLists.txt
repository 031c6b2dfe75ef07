# Reach by interpolation (paper section 3), split in two libraries so that run
# time never depends on pre-processing:
#  - interpose::reach          run time: static reach query, nearest-example
#                              index. Depends on interpose::motion only.
#  - interpose::reach_builder  offline: synthetic capture actor, scattered
#                              examples -> regular grid. Links the run time (it
#                              measures the grid it builds with the real query).
add_library(interpose_reach
  src/reach_query.cpp
  src/example_index.cpp
)
add_library(interpose::reach ALIAS interpose_reach)
target_include_directories(interpose_reach PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_reach PUBLIC interpose::motion)

add_library(interpose_reach_builder
  src/synthetic_actor.cpp
  src/reach_builder.cpp
)
add_library(interpose::reach_builder ALIAS interpose_reach_builder)
target_include_directories(interpose_reach_builder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_reach_builder PUBLIC interpose::reach interpose::motion)
