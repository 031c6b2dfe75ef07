// Fuzzes what a client does with downloaded database bytes: parse and
// re-validate through motion::Database::Create. Either a clear error or a
// database whose every pose is valid and that round-trips bit-exactly.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "interpose/wire/database_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace interpose;
  std::string error;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto db = wire::parse_database(bytes, &error);
  if (!db) {
    if (error.empty()) std::abort();
    return 0;
  }
  for (std::size_t g = 0; g < db->grids().size(); ++g)
    for (std::uint32_t node = 0; node < db->grids()[g].grid.node_count(); ++node)
      for (std::uint32_t s = 0; s < db->grids()[g].sample_count; ++s)
        if (motion::validate_pose(db->node_pose(g, node, s)) != nullptr) std::abort();
  const std::string again = wire::serialize_database(*db);
  auto back = wire::parse_database(again, &error);
  if (!back || wire::serialize_database(*back) != again) std::abort();
  return 0;
}
