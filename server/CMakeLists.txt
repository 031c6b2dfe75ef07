# interpose::server: listener, sessions, rooms, validation (Boost.Asio,
# spdlog); interpose-server is a thin main over it.
add_library(interpose_server
  src/distributed_database.cpp
  src/validation.cpp
  src/shared_state.cpp
  src/session.cpp
  src/listener.cpp
  src/server.cpp
  src/demo_database.cpp
)
add_library(interpose::server ALIAS interpose_server)
target_include_directories(interpose_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_server PUBLIC interpose::wire interpose::motion Boost::headers spdlog::spdlog Threads::Threads)

add_executable(interpose-server src/main.cpp)
target_link_libraries(interpose-server PRIVATE interpose::server Boost::program_options)
# The embedded default database (common/catalog, offline builder code) is what
# the server serves unless given a file; only the executable links it, the
# server library never depends on builders. Without it: the demo database.
if(TARGET interpose::catalog)
  target_link_libraries(interpose-server PRIVATE interpose::catalog)
  target_compile_definitions(interpose-server PRIVATE INTERPOSE_HAVE_CATALOG=1)
endif()
