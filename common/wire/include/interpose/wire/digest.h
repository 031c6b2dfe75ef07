#pragma once
// SHA-256 (OpenSSL libcrypto, EVP) for database ids and chunk verification,
// and a 64-bit pose digest for divergence checks between clients.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace interpose::wire {

using Sha256 = std::array<std::uint8_t, 32>;

Sha256 sha256(std::string_view bytes);
// As raw bytes (the form used in protocol messages).
std::string sha256_bytes(std::string_view bytes);
// Lower-case hex of raw digest bytes (any length).
std::string to_hex(std::string_view raw);

// First 8 bytes (little-endian) of SHA-256 over the floats' object
// representation: equal exactly when the poses are bit-identical (barring a
// 2^-64 collision).
std::uint64_t pose_digest(std::span<const float> pose_floats);

}  // namespace interpose::wire
