#pragma once
// Every limit and timeout of interpose-server, with its unit. All are
// configurable (interpose-server --help lists the flags); defaults suit a
// public loopback/LAN deployment of a few thousand avatars.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace interpose::server {

using Milliseconds = std::chrono::milliseconds;

struct ServerConfig {
  std::string address = "127.0.0.1";  // listen address
  std::uint16_t port = 0;             // 0: ephemeral (Server::port() tells which)
  unsigned threads = 1;               // io_context threads

  std::size_t max_clients = 4096;          // further connections get ERROR_SERVER_FULL
  std::size_t max_frame_bytes = 64 * 1024; // largest accepted incoming frame (checked before allocation)
  Milliseconds handshake_timeout{5000};    // connect -> Hello
  Milliseconds idle_timeout{30000};        // nothing received for this long -> closed
  Milliseconds heartbeat_interval{5000};   // server Ping when nothing was sent for this long
  double rate_limit_per_s = 100.0;         // sustained messages/s per session (token bucket)
  double rate_burst = 200.0;               // bucket capacity, messages
  std::size_t max_send_queue_bytes = 4 * 1024 * 1024;  // slow-consumer limit: queued bytes beyond this close the session
  int socket_send_buffer = 0;              // SO_SNDBUF in bytes, 0 = kernel default
  // Write coalescing: a session whose last write started less than this long
  // ago holds its next one until then, so the frames queued meanwhile leave
  // in one write (one syscall here, one read at the receiver). A session that
  // has been quiet that long writes at once: this adds latency (at most this
  // much) only to a busy session. 0: write whenever the previous one is done.
  // 2 ms halved the fan-out p99 at 1000 members x 1 update/s on loopback
  // (BENCHMARKS.md, Network).
  std::chrono::microseconds write_coalesce{2000};
  // Joins are announced to a room's members in batches, at most this long
  // after the first unannounced one (0: at the next turn of the event loop).
  // A newcomer's own messages flush the batch first, so this delays only the
  // news of who is there; a burst of N joins costs ~N x members / batch
  // deliveries instead of N x members single-frame writes.
  Milliseconds join_announce_delay{20};
  std::size_t database_chunk_bytes = 32 * 1024;  // chunk size of the database download
  std::string auth_token;                  // empty: no authentication
  Milliseconds stats_interval{10000};      // periodic stats log; 0 disables
  Milliseconds close_linger{1000};         // time given to flush a final Error before the socket closes

  // Parameter validation.
  std::uint32_t max_start_lead_ms = 10000;  // a start time further in the future is clamped
  std::uint32_t max_start_lag_ms = 10000;   // a start time further in the past is clamped
  std::size_t max_text_length = 256;        // Write.text, bytes
  std::int32_t max_slope_cdeg = 4500;       // |Walk.slope| when the database has no "walk" grid
  std::uint32_t max_letter_height_mm = 2000;
  std::int32_t max_coordinate_mm = 100000;  // |any position|, mm
};

}  // namespace interpose::server
