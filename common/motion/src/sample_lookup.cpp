#include "interpose/motion/sample_lookup.h"

#include <algorithm>
#include <cmath>

namespace interpose::motion {

SampleLookup lookup_sample(double normalized_time, std::uint32_t sample_count, SamplePolicy policy) {
  if (sample_count <= 1 || !std::isfinite(normalized_time)) return {};
  if (policy == SamplePolicy::kWrap) {
    double cycles = normalized_time - std::floor(normalized_time);  // [0, 1], 1 only by rounding
    double position = cycles * sample_count;
    auto index0 = static_cast<std::uint32_t>(position);
    if (index0 >= sample_count) index0 = 0, position = 0.0;
    const auto alpha = static_cast<float>(position - index0);
    return {index0, (index0 + 1) % sample_count, std::min(alpha, std::nextafter(1.0f, 0.0f))};
  }
  const double clamped = std::clamp(normalized_time, 0.0, 1.0);
  const double position = clamped * (sample_count - 1);
  auto index0 = static_cast<std::uint32_t>(position);
  if (index0 >= sample_count - 1) return {sample_count - 1, sample_count - 1, 0.0f};
  const auto alpha = static_cast<float>(position - index0);
  return {index0, index0 + 1, std::min(alpha, std::nextafter(1.0f, 0.0f))};
}

}  // namespace interpose::motion
