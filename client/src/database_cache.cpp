#include "interpose/client/database_cache.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "interpose/wire/digest.h"

namespace interpose::client {
namespace fs = std::filesystem;

namespace {
std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

bool write_file_atomically(const fs::path& path, const std::string& bytes, std::string* error) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  const fs::path temp = path.string() + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      if (error) *error = "cannot write " + temp.string();
      return false;
    }
  }
  fs::rename(temp, path, ec);
  if (ec) {
    if (error) *error = "cannot rename " + temp.string() + ": " + ec.message();
    return false;
  }
  return true;
}

std::optional<std::string> from_hex(const std::string& hex) {
  if (hex.size() % 2 != 0) return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    const std::string byte = hex.substr(i, 2);
    char* end = nullptr;
    const long v = std::strtol(byte.c_str(), &end, 16);
    if (end != byte.c_str() + 2) return std::nullopt;
    out.push_back(static_cast<char>(v));
  }
  return out;
}
}  // namespace

fs::path DatabaseCache::default_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "interpose";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "interpose";
  return fs::path(".interpose-cache");
}

fs::path DatabaseCache::path_of(const std::string& id, const char* extension) const {
  return dir_ / (wire::to_hex(id) + extension);
}

std::vector<std::string> DatabaseCache::ids() const {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() != ".db") continue;
    if (auto id = from_hex(it->path().stem().string()); id && id->size() == 32) out.push_back(*id);
  }
  return out;
}

std::optional<std::string> DatabaseCache::load(const std::string& id) const {
  auto bytes = read_file(path_of(id, ".db"));
  if (!bytes) return std::nullopt;
  if (wire::sha256_bytes(*bytes) != id) {
    std::error_code ec;
    fs::remove(path_of(id, ".db"), ec);
    return std::nullopt;
  }
  return bytes;
}

bool DatabaseCache::store(const std::string& id, const std::string& bytes, std::string* error) const {
  return write_file_atomically(path_of(id, ".db"), bytes, error);
}

std::string DatabaseCache::load_partial(const std::string& id) const {
  return read_file(path_of(id, ".part")).value_or(std::string());
}

bool DatabaseCache::store_partial(const std::string& id, const std::string& bytes, std::string* error) const {
  return write_file_atomically(path_of(id, ".part"), bytes, error);
}

bool DatabaseCache::append_partial(const std::string& id, const std::string& chunk, std::string* error) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  std::ofstream out(path_of(id, ".part"), std::ios::binary | std::ios::app);
  out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  if (!out) {
    if (error) *error = "cannot append to " + path_of(id, ".part").string();
    return false;
  }
  return true;
}

void DatabaseCache::remove_partial(const std::string& id) const {
  std::error_code ec;
  fs::remove(path_of(id, ".part"), ec);
}

}  // namespace interpose::client
