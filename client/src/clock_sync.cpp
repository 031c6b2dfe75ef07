#include "interpose/client/clock_sync.h"

#include <algorithm>

namespace interpose::client {

void ClockSync::add_sample(std::int64_t t0_local_us, std::uint64_t server_us, std::int64_t t1_local_us) {
  if (t1_local_us < t0_local_us) return;
  const double midpoint = (static_cast<double>(t0_local_us) + static_cast<double>(t1_local_us)) / 2.0;
  window_[next_] = {static_cast<double>(server_us) - midpoint, static_cast<double>(t1_local_us - t0_local_us)};
  next_ = (next_ + 1) % kWindow;
  count_ = std::min(count_ + 1, kWindow);
  const auto best = std::min_element(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(count_),
                                     [](const Sample& a, const Sample& b) { return a.rtt_us < b.rtt_us; });
  best_offset_us_ = best->offset_us;
  best_rtt_us_ = best->rtt_us;
}

}  // namespace interpose::client
