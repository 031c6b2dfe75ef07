#include "interpose/wire/digest.h"

#include <openssl/evp.h>

#include <cstdlib>
#include <cstring>

namespace interpose::wire {

Sha256 sha256(std::string_view bytes) {
  Sha256 out{};
  unsigned int length = 0;
  // EVP_Digest only fails on allocation failure inside OpenSSL.
  if (EVP_Digest(bytes.data(), bytes.size(), out.data(), &length, EVP_sha256(), nullptr) != 1 ||
      length != out.size())
    std::abort();
  return out;
}

std::string sha256_bytes(std::string_view bytes) {
  const Sha256 digest = sha256(bytes);
  return std::string(reinterpret_cast<const char*>(digest.data()), digest.size());
}

std::string to_hex(std::string_view raw) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(raw.size() * 2);
  for (const char c : raw) {
    const auto b = static_cast<unsigned char>(c);
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 15]);
  }
  return out;
}

std::uint64_t pose_digest(std::span<const float> pose_floats) {
  const Sha256 digest =
      sha256(std::string_view(reinterpret_cast<const char*>(pose_floats.data()), pose_floats.size_bytes()));
  std::uint64_t out = 0;
  for (int i = 7; i >= 0; --i) out = (out << 8) | digest[static_cast<std::size_t>(i)];
  return out;
}

}  // namespace interpose::wire
