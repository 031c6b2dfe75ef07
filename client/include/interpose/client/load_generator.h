#pragma once
// The load generator behind interpose-bots: N Clients in one process and one
// room, each sending parameter changes at a fixed rate, all measuring what
// they receive. Latency is send -> receive on the same steady clock (bots
// share the process): for each (receiver, sender) pair the k-th update
// received is the sender's k-th sent, because the server relays one sender's
// updates in order and loses none; a count mismatch at the end is reported
// as lost.
//
// Pose-streaming comparison: the same avatar streamed as full poses at
// pose_stream_hz, each pose (segments x 4 quaternion components x 16 bit) +
// root position (3 x 32 bit), payload only, no framing.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>

namespace interpose::client {

struct LoadOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 7450;
  std::string room = "bots";
  std::uint32_t bots = 10;
  double rate_hz = 1.0;            // parameter changes per bot per second
  std::chrono::milliseconds warmup{1000};    // after every bot joined, before measuring
  std::chrono::milliseconds duration{5000};  // measurement window
  std::chrono::milliseconds drain{1000};     // after the window, for in-flight updates
  std::filesystem::path cache_dir;  // empty: a fresh temp dir (cold start), removed afterwards
  // reach: ReachPose targets inside the served database's "reach" grid;
  // walk: Generic messages over its 1-D "walk" grid (slope). A database
  // without the grid counts as an error for every bot (nothing is sent).
  std::string kind = "reach";
  double pose_stream_hz = 20.0;
  std::chrono::milliseconds connect_timeout{30000};
  // 0: react to every socket event at once. > 0: poll the sockets every this
  // many ms, so that each read takes several updates (fewer syscalls per
  // update, up to this much added latency, which the report includes).
  std::chrono::milliseconds poll_interval{0};
  // io threads; bot i lives on thread i % threads. Latency stays comparable:
  // all threads share the process's steady clock.
  std::size_t threads = 1;
  // Bots keep no replicas of the others by default: they count and time
  // deliveries, and a room of N bots would hold N^2 replicas (10^6 for 1000,
  // each delivery a cache miss) and measure the bots' bookkeeping instead of
  // the server. true: every bot is a full client (interpose-bots --keep-replicas).
  bool keep_replicas = false;
};

struct LoadReport {
  std::uint32_t bots = 0;
  std::uint32_t joined = 0;
  double seconds = 0;                 // measurement window
  std::uint64_t updates_sent = 0;     // in the window
  std::uint64_t deliveries = 0;       // updates received by bots from updates sent in the window
  std::uint64_t expected = 0;         // updates_sent x (bots - 1)
  std::uint64_t lost = 0;             // expected - deliveries (after the drain)
  double deliveries_per_s = 0;
  double latency_p50_ms = 0, latency_p90_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;
  double update_frame_bytes = 0;      // mean wire size of a relayed update (framing included)
  double bytes_per_avatar_per_s = 0;  // one avatar's relayed updates per second, per receiver
  double pose_stream_bytes_per_avatar_per_s = 0;
  double pose_stream_ratio = 0;       // pose streaming / parameter messages
  std::uint32_t skeleton_segments = 0;
  double cold_first_pose_ms = 0;      // first bot: connect -> download -> join -> first pose
  double warm_first_pose_ms_max = 0;  // the other bots (warm cache), worst
  double warm_first_pose_ms_median = 0;
  double database_download_ms = 0;    // first bot: connect -> database ready
  std::uint64_t database_bytes = 0;   // received by the first bot
  std::uint64_t database_bytes_other_bots = 0;  // all other bots together (0 with a warm cache)
  std::uint64_t errors = 0;           // Error messages received + disconnects + failed syntheses
  std::string error_detail;

  std::string to_json() const;
  std::string to_text() const;
};

// Runs the whole load on `threads` io threads; the calling thread
// orchestrates. Bounded by connect_timeout + warmup + duration + drain.
LoadReport run_load(const LoadOptions& options);

}  // namespace interpose::client
