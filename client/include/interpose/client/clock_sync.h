#pragma once
// Server clock estimate from Ping/Pong round trips (NTP-style): a sample
// (t0 local send, s server stamp, t1 local receive) gives
//   offset = s - (t0 + t1) / 2,  round trip = t1 - t0,
// with an error of at most half the round trip. The estimate uses the sample
// of smallest round trip among the last kWindow, which rejects samples
// delayed by queueing. Times in microseconds.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace interpose::client {

class ClockSync {
 public:
  static constexpr std::size_t kWindow = 16;

  // Ignores samples with t1 < t0.
  void add_sample(std::int64_t t0_local_us, std::uint64_t server_us, std::int64_t t1_local_us);
  bool synchronized() const { return count_ > 0; }
  std::size_t samples() const { return count_; }
  // server - local, microseconds (0 before the first sample).
  double offset_us() const { return best_offset_us_; }
  // Round trip of the sample in use.
  double round_trip_us() const { return best_rtt_us_; }
  double server_time_us(std::int64_t local_us) const { return static_cast<double>(local_us) + best_offset_us_; }

 private:
  struct Sample {
    double offset_us = 0, rtt_us = 0;
  };
  std::array<Sample, kWindow> window_{};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  double best_offset_us_ = 0, best_rtt_us_ = 0;
};

}  // namespace interpose::client
