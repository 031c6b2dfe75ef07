#pragma once
// The server's database in the form it is distributed: serialized once,
// identified by its SHA-256, cut into chunks whose frames are also encoded
// once and shared (read-only) by every session that downloads them.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/wire/database_codec.h"
#include "interpose/wire/protocol.h"

namespace interpose::server {

class DistributedDatabase {
 public:
  // chunk_bytes >= 1. Fails when the serialized database exceeds 2 GiB.
  static std::shared_ptr<const DistributedDatabase> Create(motion::Database database,
                                                           const wire::DatabaseMetadata& metadata,
                                                           std::size_t chunk_bytes, std::string* error);
  // Loads serialized bytes (a file written by serialize_database), validated.
  static std::shared_ptr<const DistributedDatabase> FromBytes(std::string bytes, std::size_t chunk_bytes,
                                                              std::string* error);

  const motion::Database& database() const { return database_; }
  const std::string& bytes() const { return bytes_; }
  const std::string& id() const { return manifest_.id(); }  // raw SHA-256
  const pb::DatabaseManifest& manifest() const { return manifest_; }
  std::size_t chunk_count() const { return chunk_frames_.size(); }
  // Encoded Envelope{database_chunk} frame of chunk i.
  const std::shared_ptr<const std::string>& chunk_frame(std::size_t i) const { return chunk_frames_[i]; }
  std::size_t chunk_payload_bytes(std::size_t i) const;

 private:
  DistributedDatabase(motion::Database database, std::string bytes, std::size_t chunk_bytes);
  motion::Database database_;
  std::string bytes_;
  std::size_t chunk_bytes_;
  pb::DatabaseManifest manifest_;
  std::vector<std::shared_ptr<const std::string>> chunk_frames_;
};

}  // namespace interpose::server
