#pragma once
// The one function that maps a normalized time onto a uniformly sampled motion
// (in the spirit of ACL's find_linear_interpolation_samples).
//
// A motion of n >= 1 samples spans normalized time [0, 1]:
//  - kClamp (finite motions): sample k sits at k / (n - 1); times outside [0, 1]
//    are clamped to the first / last sample.
//  - kWrap (cycles): the cycle's n samples sit at k / n and sample n would equal
//    sample 0 again, so time 1 wraps to 0; any finite time wraps into [0, 1).
// Returns the two samples to blend and alpha in [0, 1): result =
// blend(sample[index0], sample[index1], alpha). At an exact key alpha is 0 and
// index0 is that key. Non-finite time gives sample 0 with alpha 0.

#include <cstdint>

namespace interpose::motion {

enum class SamplePolicy : std::uint8_t { kClamp = 0, kWrap = 1 };

struct SampleLookup {
  std::uint32_t index0 = 0;
  std::uint32_t index1 = 0;
  float alpha = 0.0f;
};

SampleLookup lookup_sample(double normalized_time, std::uint32_t sample_count, SamplePolicy policy);

}  // namespace interpose::motion
