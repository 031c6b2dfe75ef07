// lookup_sample: edges of both policies (t = 0, last sample, exact keys,
// between keys, wrap at 1, negative, NaN).

#include "interpose/motion/sample_lookup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace interpose::motion {
namespace {

void expect_lookup(double t, std::uint32_t n, SamplePolicy policy, std::uint32_t i0, std::uint32_t i1, float alpha) {
  const SampleLookup s = lookup_sample(t, n, policy);
  EXPECT_EQ(s.index0, i0) << "t " << t << " n " << n;
  EXPECT_EQ(s.index1, i1) << "t " << t << " n " << n;
  EXPECT_NEAR(s.alpha, alpha, 1e-6f) << "t " << t << " n " << n;
  EXPECT_GE(s.alpha, 0.0f);
  EXPECT_LT(s.alpha, 1.0f);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SampleLookupClamp, Edges) {
  const auto c = SamplePolicy::kClamp;
  expect_lookup(0.0, 5, c, 0, 1, 0.0f);     // first sample
  expect_lookup(1.0, 5, c, 4, 4, 0.0f);     // last sample
  expect_lookup(0.25, 5, c, 1, 2, 0.0f);    // exact key
  expect_lookup(0.75, 5, c, 3, 4, 0.0f);    // exact key before the last
  expect_lookup(0.3, 5, c, 1, 2, 0.2f);     // between keys
  expect_lookup(0.99, 5, c, 3, 4, 0.96f);
  expect_lookup(-0.5, 5, c, 0, 1, 0.0f);    // negative: clamped to the first
  expect_lookup(1.5, 5, c, 4, 4, 0.0f);     // past the end: the last
  expect_lookup(kInf, 5, c, 0, 0, 0.0f);    // non-finite: sample 0
  expect_lookup(kNaN, 5, c, 0, 0, 0.0f);
  expect_lookup(0.5, 1, c, 0, 0, 0.0f);     // single sample
  expect_lookup(0.5, 0, c, 0, 0, 0.0f);
  expect_lookup(0.5, 2, c, 0, 1, 0.5f);
}

TEST(SampleLookupWrap, Edges) {
  const auto w = SamplePolicy::kWrap;
  expect_lookup(0.0, 4, w, 0, 1, 0.0f);
  expect_lookup(0.75, 4, w, 3, 0, 0.0f);    // last sample, blends towards sample 0
  expect_lookup(0.25, 4, w, 1, 2, 0.0f);    // exact key
  expect_lookup(0.3, 4, w, 1, 2, 0.2f);     // between keys
  expect_lookup(0.875, 4, w, 3, 0, 0.5f);   // between the last sample and the wrap
  expect_lookup(1.0, 4, w, 0, 1, 0.0f);     // wrap at 1
  expect_lookup(2.5, 4, w, 2, 3, 0.0f);     // several cycles
  expect_lookup(-0.25, 4, w, 3, 0, 0.0f);   // negative wraps backwards
  expect_lookup(-1.125, 4, w, 3, 0, 0.5f);
  expect_lookup(kNaN, 4, w, 0, 0, 0.0f);
  expect_lookup(-kInf, 4, w, 0, 0, 0.0f);
  expect_lookup(0.5, 1, w, 0, 0, 0.0f);
}

TEST(SampleLookup, AlphaStaysBelowOneJustBeforeTheEnd) {
  const double just_below_one = std::nextafter(1.0, 0.0);
  const SampleLookup wrap = lookup_sample(just_below_one, 3, SamplePolicy::kWrap);
  EXPECT_LT(wrap.alpha, 1.0f);
  EXPECT_LT(wrap.index0, 3u);
  const SampleLookup clamp = lookup_sample(just_below_one, 3, SamplePolicy::kClamp);
  EXPECT_LT(clamp.alpha, 1.0f);
  EXPECT_LE(clamp.index1, 2u);
}

TEST(SampleLookup, MonotoneAndContinuousInsideAMotion) {
  // Blended sample position index0 + alpha never jumps backwards across [0, 1).
  for (const auto policy : {SamplePolicy::kClamp, SamplePolicy::kWrap}) {
    double previous = 0.0;
    for (int k = 0; k < 1000; ++k) {
      const SampleLookup s = lookup_sample(k / 1000.0, 7, policy);
      const double position = s.index0 + static_cast<double>(s.alpha);
      EXPECT_GE(position, previous);
      EXPECT_LT(position - previous, 0.05) << "jump at " << k;
      previous = position;
    }
  }
}

}  // namespace
}  // namespace interpose::motion
