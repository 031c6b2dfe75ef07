# Chalkboard writing geometry: a built-in stroke alphabet and the layout of
# text into a timed hand path on a board plane. Pure geometry (no reach code).
add_library(interpose_writing
  src/alphabet.cpp
  src/layout.cpp
)
add_library(interpose::writing ALIAS interpose_writing)
target_include_directories(interpose_writing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_writing PUBLIC interpose::motion)
