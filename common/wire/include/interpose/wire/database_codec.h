#pragma once
// motion::Database <-> pb::Database (proto/database.proto) and the serialized
// form the server distributes. Floats are copied bit-exactly, so
// from_proto(to_proto(db)) reproduces db exactly. from_proto rebuilds through
// Skeleton::Create, RegularGrid::Create and Database::Create, so a database
// received from the network passes every invariant check of the motion core
// before any synthesis touches it; errors name the offending element.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "interpose/motion/database.h"
#include "interpose/wire/protocol.h"

namespace interpose::wire {

// Bumped with any incompatible change of proto/database.proto.
inline constexpr std::uint32_t kDatabaseFormatVersion = 1;

struct DatabaseMetadata {
  std::string name;
  std::string description;
  std::string source;
};

pb::Database to_proto(const motion::Database& database, const DatabaseMetadata& metadata = {});
std::optional<motion::Database> from_proto(const pb::Database& message, std::string* error,
                                           DatabaseMetadata* metadata = nullptr);

// Deterministic serialization (same database -> same bytes -> same SHA-256).
std::string serialize_database(const motion::Database& database, const DatabaseMetadata& metadata = {});
// Parses and validates serialized bytes.
std::optional<motion::Database> parse_database(std::string_view bytes, std::string* error,
                                               DatabaseMetadata* metadata = nullptr);

}  // namespace interpose::wire
