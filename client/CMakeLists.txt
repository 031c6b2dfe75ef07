# interpose::client: connection, handshake, database download and cache,
# room replica, clock sync and synthesis; interpose-client and interpose-bots
# are thin mains over it.
add_library(interpose_client
  src/database_cache.cpp
  src/database_registry.cpp
  src/synthesis.cpp
  src/clock_sync.cpp
  src/client.cpp
  src/load_generator.cpp
  src/scenario.cpp
)
add_library(interpose::client ALIAS interpose_client)
target_include_directories(interpose_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The motion runtimes only (actions pulls in reach, synthesis and writing);
# never a builder library: a client receives its database.
target_link_libraries(interpose_client PUBLIC interpose::wire interpose::motion interpose::actions Boost::headers spdlog::spdlog
  Threads::Threads)

add_executable(interpose-bots src/bots_main.cpp)
target_link_libraries(interpose-bots PRIVATE interpose::client Boost::program_options)

add_executable(interpose-client src/client_main.cpp)
target_link_libraries(interpose-client PRIVATE interpose::client interpose::bvh Boost::program_options)
