#include "interpose/server/distributed_database.h"

#include <algorithm>

#include "interpose/wire/digest.h"
#include "interpose/wire/framing.h"

namespace interpose::server {

DistributedDatabase::DistributedDatabase(motion::Database database, std::string bytes, std::size_t chunk_bytes)
    : database_(std::move(database)), bytes_(std::move(bytes)), chunk_bytes_(chunk_bytes) {
  const std::size_t count = (bytes_.size() + chunk_bytes_ - 1) / chunk_bytes_;
  manifest_.set_id(wire::sha256_bytes(bytes_));
  manifest_.set_size(bytes_.size());
  manifest_.set_chunk_size(static_cast<std::uint32_t>(chunk_bytes_));
  manifest_.set_chunk_count(static_cast<std::uint32_t>(count));
  for (std::size_t i = 0; i < count; ++i) {
    const std::string_view chunk = std::string_view(bytes_).substr(i * chunk_bytes_, chunk_bytes_);
    manifest_.add_chunk_sha256(wire::sha256_bytes(chunk));
    pb::Envelope envelope;
    envelope.mutable_database_chunk()->set_index(static_cast<std::uint32_t>(i));
    envelope.mutable_database_chunk()->set_data(chunk.data(), chunk.size());
    chunk_frames_.push_back(std::make_shared<const std::string>(wire::encode_frame(envelope)));
  }
}

std::size_t DistributedDatabase::chunk_payload_bytes(std::size_t i) const {
  return std::min(chunk_bytes_, bytes_.size() - i * chunk_bytes_);
}

std::shared_ptr<const DistributedDatabase> DistributedDatabase::Create(motion::Database database,
                                                                       const wire::DatabaseMetadata& metadata,
                                                                       std::size_t chunk_bytes, std::string* error) {
  std::string bytes = wire::serialize_database(database, metadata);
  return FromBytes(std::move(bytes), chunk_bytes, error);
}

std::shared_ptr<const DistributedDatabase> DistributedDatabase::FromBytes(std::string bytes, std::size_t chunk_bytes,
                                                                          std::string* error) {
  if (chunk_bytes == 0 || chunk_bytes > (1u << 24)) {
    if (error) *error = "database chunk size must be in [1, 16 MiB], got " + std::to_string(chunk_bytes);
    return nullptr;
  }
  auto database = wire::parse_database(bytes, error);
  if (!database) return nullptr;
  return std::shared_ptr<const DistributedDatabase>(
      new DistributedDatabase(std::move(*database), std::move(bytes), chunk_bytes));
}

}  // namespace interpose::server
