# interpose::server: listener, sessions, rooms, validation (Boost.Asio,
# spdlog); interpose-server is a thin main over it.
add_library(interpose_server
  src/distributed_database.cpp
  src/validation.cpp
  src/shared_state.cpp
  src/session.cpp
  src/listener.cpp
  src/server.cpp
)
add_library(interpose::server ALIAS interpose_server)
target_include_directories(interpose_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# interpose::writing (runtime stroke alphabet, depends only on motion): the
# server accepts exactly the Write text the clients' layout can draw.
target_link_libraries(interpose_server PUBLIC interpose::wire interpose::motion interpose::writing Boost::headers spdlog::spdlog Threads::Threads)

add_executable(interpose-server src/main.cpp)
# The embedded default database (common/catalog, offline builder code) is what
# the server serves unless given a file; only the executable links it, the
# server library never depends on builders.
target_link_libraries(interpose-server PRIVATE interpose::server interpose::catalog Boost::program_options)
