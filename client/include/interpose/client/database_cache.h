#pragma once
// On-disk cache of downloaded databases, keyed by their SHA-256:
//   <dir>/<hex id>.db    complete, verified databases
//   <dir>/<hex id>.part  an interrupted download: a prefix of whole chunks
// Default dir: $XDG_CACHE_HOME/interpose, else $HOME/.cache/interpose.
// Everything read back is verified again (load() re-hashes, the client
// re-checks partial chunks against the manifest), so a damaged cache costs a
// download, never a wrong database.
//
// A Client looks in its DatabaseRegistry (database_registry.h: databases
// already decoded by the process's Clients) before this cache, so a process
// of many Clients reads, hashes and parses a cached database once.
//
// Thread safety: the methods are const and touch only files. Clients of one
// registry that share a dir append to an id's .part file only while holding
// the registry's download claim for it, so two of them never interleave
// chunks; complete files are written by rename. Separate processes sharing
// a dir are not coordinated.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace interpose::client {

class DatabaseCache {
 public:
  explicit DatabaseCache(std::filesystem::path dir) : dir_(std::move(dir)) {}
  // $XDG_CACHE_HOME/interpose or $HOME/.cache/interpose (or ./.interpose-cache
  // when neither variable is set).
  static std::filesystem::path default_dir();

  const std::filesystem::path& dir() const { return dir_; }
  // Raw ids of the complete databases present (not yet verified).
  std::vector<std::string> ids() const;
  // The bytes of database `id` when present and their SHA-256 matches; a
  // mismatching file is deleted.
  std::optional<std::string> load(const std::string& id) const;
  // Writes atomically (temp file + rename). False with *error on I/O failure.
  bool store(const std::string& id, const std::string& bytes, std::string* error) const;

  // Partial download of `id` (empty when none).
  std::string load_partial(const std::string& id) const;
  bool store_partial(const std::string& id, const std::string& bytes, std::string* error) const;
  // Appends one verified chunk to the partial download.
  bool append_partial(const std::string& id, const std::string& chunk, std::string* error) const;
  void remove_partial(const std::string& id) const;

 private:
  std::filesystem::path path_of(const std::string& id, const char* extension) const;
  std::filesystem::path dir_;
};

}  // namespace interpose::client
