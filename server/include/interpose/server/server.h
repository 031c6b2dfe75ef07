#pragma once
// interpose-server's core (Boost.Asio), in the shape of Beast's chat-multi
// example: a Listener accepts, each connection is a Session (one strand, a
// read loop and a bounded write queue), and SharedState holds the rooms and
// relays one immutable encoded frame per broadcast to every member.
//
// Protocol (proto/protocol.proto): Hello -> Welcome (manifest) -> optional
// DatabaseRequest -> chunks -> Join -> Joined (snapshot) -> ParameterUpdates
// both ways. Violations get an Error naming the problem, and fatal ones close
// the connection; other sessions are unaffected.
//
// Threading: the Server runs on the io_context it is given; the caller runs
// that io_context on any number of threads (config.threads is a hint for
// main). Every public member is thread-safe.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "interpose/server/config.h"
#include "interpose/server/distributed_database.h"

namespace interpose::server {

struct ServerStats {
  std::uint64_t clients = 0;            // sessions currently open
  std::uint64_t accepted = 0;           // connections accepted in total
  std::uint64_t rejected_full = 0;      // refused by max_clients
  std::uint64_t messages_in = 0;        // frames decoded
  std::uint64_t messages_out = 0;       // frames queued for sending (every delivery counts)
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;          // bytes written to sockets
  std::uint64_t database_bytes_served = 0;  // chunk payload bytes queued
  std::uint64_t updates_relayed = 0;    // accepted parameter updates
  std::uint64_t protocol_errors = 0;    // Errors sent
  std::uint64_t slow_consumers = 0;     // sessions closed for a full send queue
};

class SharedState;
class Listener;

class Server {
 public:
  Server(boost::asio::io_context& io, ServerConfig config, std::shared_ptr<const DistributedDatabase> database);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and starts accepting; returns false with *error when binding fails.
  bool start(std::string* error);
  // The bound port (after start).
  std::uint16_t port() const { return port_; }
  // Graceful stop: closes the listener and the stats timer, sends every session an Error
  // (shutting down) and closes it. The io_context then runs out of work.
  void stop();
  ServerStats stats() const;
  // The server clock (ms since the server started, plus 1000 so that it is
  // never 0, which means "now" on the wire), as stamped in updates.
  std::uint64_t now_ms() const;

 private:
  void arm_stats();
  boost::asio::io_context& io_;
  boost::asio::steady_timer stats_timer_;
  std::shared_ptr<SharedState> state_;
  std::shared_ptr<Listener> listener_;
  std::uint16_t port_ = 0;
  std::atomic<bool> running_{false};
};

}  // namespace interpose::server
