#pragma once
// In-process sharing of decoded databases: every Client of a process that
// uses database <id> (raw 32-byte SHA-256 of its bytes) uses one
// motion::Database object, decoded once, instead of each reading, hashing,
// parsing and keeping its own copy (a load generator runs 1000 Clients in
// one process). A Client consults the registry before its disk cache and
// before downloading, offers the ids held here in its Hello, and publishes
// what it loaded.
//
// Only verified databases go in: a Client publishes after the bytes' SHA-256
// matched the id and wire::parse_database validated them. The registry
// trusts its publishers (it never sees bytes).
//
// Ownership: the registry holds weak references only. The Clients (and
// anything else holding the shared_ptr) own a Database; it is destroyed with
// its last owner, and its entry then expires (find() misses it, live()
// omits it; the dead entry is pruned on the next publish or claim).
//
// Downloads are shared too: claim(id) marks one Client as downloading id;
// another Client that would download id instead wait()s and is woken when
// the database is published or the claim ends without it (that Client
// failed, stopped or went away), and then looks again (find, else claim).
//
// Thread safety: every member may be called concurrently from any thread
// (one mutex, held for map operations only, never while decoding; wake-ups
// are posted to the waiter's executor, never run inline). The Database is
// const and immutable, safe to read from any number of threads at once. A
// Synthesizer is not shared: it has per-call scratch (synthesis.h), so each
// Client builds its own over the shared Database (a few grid look-ups).
//
// A registry must be owned by a std::shared_ptr: Tickets keep it alive.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <boost/asio/any_io_executor.hpp>

#include "interpose/motion/database.h"

namespace interpose::client {

class DatabaseRegistry : public std::enable_shared_from_this<DatabaseRegistry> {
 public:
  using DatabasePtr = std::shared_ptr<const motion::Database>;

  // A claim or a wait. Move-only; destroying or reset()ting it ends what it
  // stands for (a claim: wakes the waiters; a wait: no wake-up after reset()
  // returns, so its executor may go away then).
  class Ticket {
   public:
    Ticket() = default;
    Ticket(Ticket&& other) noexcept;
    Ticket& operator=(Ticket&& other) noexcept;
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    ~Ticket() { reset(); }
    void reset();
    explicit operator bool() const { return registry_ != nullptr; }
    const std::string& id() const { return id_; }

   private:
    friend class DatabaseRegistry;
    std::shared_ptr<DatabaseRegistry> registry_;
    std::string id_;
    std::uint64_t token_ = 0;
    bool claim_ = false;
  };

  // The process-wide registry: what every Client uses unless
  // ClientOptions::registry names another. Never destroyed before the
  // Clients that hold it.
  static const std::shared_ptr<DatabaseRegistry>& process();

  // The live database `id`, or null.
  DatabasePtr find(const std::string& id) const;
  // Publishes a verified `database` as `id` (non-null) and wakes every
  // waiter of id. When `id` is live already, that object stays and is
  // returned (concurrent loaders converge on one); otherwise `database`.
  DatabasePtr publish(const std::string& id, DatabasePtr database);
  // Owning references to every live database, with their ids: a Client pins
  // the ones it offers in its Hello until the Welcome, so that an offered id
  // cannot expire before it is used.
  std::vector<std::pair<std::string, DatabasePtr>> live() const;

  // Marks the caller as downloading `id`. Empty when another claim on id is
  // held (wait() for it then) or id is live (find() it).
  Ticket claim(const std::string& id);
  // Posts `wake` to `executor` once: when `id` is published or its claim
  // ends, whichever is first; at once when id has no claim. Never calls it
  // inline. The waiter then looks again: find(), else claim(), else wait().
  Ticket wait(const std::string& id, boost::asio::any_io_executor executor, std::function<void()> wake);

  // Diagnostics and tests: entries whose database is live; waits pending.
  std::size_t live_count() const;
  std::size_t waiting_count() const;

 private:
  struct Waiter {
    std::uint64_t token;
    boost::asio::any_io_executor executor;
    std::function<void()> wake;
  };
  struct Entry {
    std::weak_ptr<const motion::Database> database;
    std::uint64_t claim = 0;  // token of the claim, 0: none
    std::vector<Waiter> waiters;
  };
  void release(const std::string& id, std::uint64_t token, bool claim);
  void wake_locked(Entry& entry);
  void prune_locked();
  Ticket ticket(const std::string& id, std::uint64_t token, bool claim);

  mutable std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
  std::uint64_t next_token_ = 1;
};

}  // namespace interpose::client
