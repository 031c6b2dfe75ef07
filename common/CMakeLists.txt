# common/: the motion library (motion/ core, no Asio or Protobuf), its offline
# builders, importers, the wire conversions both sides share, and the
# command-line tool.
interpose_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR})
