# Whole motions from a parameter (paper sections 4-5): reach motions, the
# helical path and chalkboard writing. Two libraries, run time never depending
# on pre-processing:
#  - interpose::actions          run time: reach-motion plan / frame / clip
#                                jobs, helix and writing path motions. Depends
#                                on motion, reach, synthesis, writing only.
#  - interpose::actions_builder  offline: the reach-motion actor (rest -> reach
#                                -> hold -> return) and the reach-motion grid
#                                builder.
add_library(interpose_actions
  src/reach_motion.cpp
  src/path_motion.cpp
)
add_library(interpose::actions ALIAS interpose_actions)
target_include_directories(interpose_actions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_actions PUBLIC interpose::motion interpose::reach interpose::synthesis interpose::writing)

add_library(interpose_actions_builder
  src/reach_motion_builder.cpp
)
add_library(interpose::actions_builder ALIAS interpose_actions_builder)
target_include_directories(interpose_actions_builder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_actions_builder PUBLIC interpose::motion interpose::reach_builder interpose::motions)
