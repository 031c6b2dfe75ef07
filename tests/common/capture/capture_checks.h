#pragma once
// Plausibility of a capture gait grid at an intermediate parameter value,
// shared by the synthetic and the real-data tests: what the issue asks of
// "synthesize at intermediate values".

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "interpose/capture/capture_gait.h"
#include "interpose/motions/gait_builder.h"
#include "interpose/synthesis/motion_window.h"

namespace interpose::capture::testing {

inline double horizontal_length(const motion::Vec3& d) {
  return std::hypot(static_cast<double>(d.x), static_cast<double>(d.z));
}

// Checks the grid at the value halfway between the estimates of takes a and b
// (indices into report.clips, parameters adjacent in sorted order):
//  - cycle duration and per-cycle horizontal displacement between those of a and b;
//  - contact pattern: over 4 played cycles, one left and one right touchdown
//    per cycle (+-1 overall), the right landing at a phase after the left
//    within the phases of a and b widened by 0.1;
//  - no pop: a sweep over the whole parameter range moves no segment farther
//    per frame than the data's own largest per-frame move at the same rate.
inline void expect_plausible_midpoint(const motion::Database& database, const CaptureGaitReport& report,
                                      const std::vector<CaptureClip>& takes, std::size_t a, std::size_t b,
                                      const CaptureGaitOptions& options = {}) {
  SCOPED_TRACE("between " + report.clips[a].file + " and " + report.clips[b].file);
  const float pa = report.clips[a].parameter, pb = report.clips[b].parameter;
  const float mid = 0.5f * (pa + pb);
  synthesis::MotionWindow window;
  ASSERT_TRUE(synthesis::MotionWindow::Compute(database, 0, {&mid, 1}, &window).ok());
  const double da = report.clips[a].cycle_duration_s, db = report.clips[b].cycle_duration_s;
  EXPECT_GE(window.duration, std::min(da, db) - 1e-4);
  EXPECT_LE(window.duration, std::max(da, db) + 1e-4);
  const double sa = 2.0 * report.clips[a].step_length_m, sb = 2.0 * report.clips[b].step_length_m;
  const double stride = horizontal_length(window.cycle_displacement);
  EXPECT_GE(stride, std::min(sa, sb) - 1e-4);
  EXPECT_LE(stride, std::max(sa, sb) + 1e-4);

  // Contact pattern over 4 cycles at 30 Hz.
  std::string error;
  const double rate = 30.0;
  const auto played = play_gait(database, mid, mid, 4.0 * window.duration, rate, &error);
  ASSERT_TRUE(played) << error;
  const auto left = motions::find_body_point(database.skeleton(), takes[0].feet.left, &error);
  const auto right = motions::find_body_point(database.skeleton(), takes[0].feet.right, &error);
  ASSERT_TRUE(left && right) << error;
  const motion::Vec3 travel = played->frame(played->frame_count() - 1).position(0) - played->frame(0).position(0);
  const double threshold = options.analysis.contact_speed_fraction * horizontal_length(travel) / played->duration();
  const auto lt = motions::touchdown_times(*played, *left, threshold);
  const auto rt = motions::touchdown_times(*played, *right, threshold);
  EXPECT_GE(lt.size(), 3u);
  EXPECT_LE(lt.size(), 5u);
  EXPECT_LE(std::abs(static_cast<long>(lt.size()) - static_cast<long>(rt.size())), 1);
  const double phase_a = report.grid.cycles[a].right_touchdown_phase;
  const double phase_b = report.grid.cycles[b].right_touchdown_phase;
  std::size_t checked = 0;
  for (double t : lt) {
    const auto next = std::upper_bound(rt.begin(), rt.end(), t);
    if (next == rt.end()) continue;
    const double phase = (*next - t) / window.duration;
    EXPECT_GE(phase, std::min(phase_a, phase_b) - 0.1) << "left at " << t << " s";
    EXPECT_LE(phase, std::max(phase_a, phase_b) + 0.1) << "left at " << t << " s";
    ++checked;
  }
  EXPECT_GE(checked, 2u);

  // No pop during a sweep over the whole range (6 cycles), against the data's own largest move.
  float lo = report.clips[0].parameter, hi = lo;
  for (const CaptureClipReport& c : report.clips) lo = std::min(lo, c.parameter), hi = std::max(hi, c.parameter);
  const auto sweep = play_gait(database, lo, hi, 6.0 * window.duration, rate, &error);
  ASSERT_TRUE(sweep) << error;
  double data = 0.0;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const motions::Clip section = walking_section(takes[i], report.clips[i].analysis);
    data = std::max(data, max_frame_displacement(section) * section.frame_rate_hz / rate);
  }
  const double swept = max_frame_displacement(*sweep);
  EXPECT_GT(swept, 0.0);
  EXPECT_LE(swept, data) << "sweep " << swept << " m per frame, data " << data;
}

}  // namespace interpose::capture::testing
