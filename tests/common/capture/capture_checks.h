#pragma once
// Plausibility of a capture gait grid at an intermediate parameter value,
// shared by the synthetic and the real-data tests: what the issue asks of
// "synthesize at intermediate values".

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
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
//  - contact pattern: over 4 played cycles, as many touchdowns of each foot
//    as the grid's own cycles at a and b show (between their counts), 3-5
//    left ones, and the right foot landing at a phase after the left within
//    the neighbours' phases widened by 0.1;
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
  // 1 % slack below: turning cycles' displacements point in different
  // directions (cycle-start frame), and their lerp is shorter than either.
  EXPECT_GE(stride, 0.99 * std::min(sa, sb) - 1e-4);
  EXPECT_LE(stride, std::max(sa, sb) + 1e-4);

  // Contact pattern over 4 cycles at 30 Hz: the same detector on the played
  // midpoint and on the played neighbouring takes (the grid's own cycles at
  // their parameters) finds as many touchdowns per foot, the right foot
  // landing at a phase after the left within the neighbours' phases.
  std::string error;
  const double rate = 30.0;
  const auto left = motions::find_body_point(database.skeleton(), takes[0].feet.left, &error);
  const auto right = motions::find_body_point(database.skeleton(), takes[0].feet.right, &error);
  ASSERT_TRUE(left && right) << error;
  struct Contacts {
    std::vector<double> left, right;
    double duration = 0.0;
  };
  auto contacts = [&](float p) {
    Contacts c;
    synthesis::MotionWindow w;
    EXPECT_TRUE(synthesis::MotionWindow::Compute(database, 0, {&p, 1}, &w).ok());
    c.duration = w.duration;
    const auto played = play_gait(database, p, p, 4.0 * w.duration, rate, &error);
    EXPECT_TRUE(played) << error;
    if (!played) return c;
    const motion::Vec3 travel = played->frame(played->frame_count() - 1).position(0) - played->frame(0).position(0);
    const double threshold = options.analysis.contact_speed_fraction * horizontal_length(travel) / played->duration();
    c.left = motions::touchdown_times(*played, *left, threshold);
    c.right = motions::touchdown_times(*played, *right, threshold);
    return c;
  };
  auto right_phases = [](const Contacts& c) {
    std::vector<double> phases;
    for (double t : c.left) {
      const auto next = std::upper_bound(c.right.begin(), c.right.end(), t);
      if (next != c.right.end()) phases.push_back(std::fmod((*next - t) / c.duration, 1.0));
    }
    return phases;
  };
  const Contacts ca = contacts(pa), cb = contacts(pb), cm = contacts(mid);
  EXPECT_GE(cm.left.size(), 3u);
  EXPECT_LE(cm.left.size(), 5u);
  EXPECT_GE(cm.left.size(), std::min(ca.left.size(), cb.left.size()));
  EXPECT_LE(cm.left.size(), std::max(ca.left.size(), cb.left.size()));
  EXPECT_GE(cm.right.size(), std::min(ca.right.size(), cb.right.size()));
  EXPECT_LE(cm.right.size(), std::max(ca.right.size(), cb.right.size()));
  std::vector<double> neighbour_phases = right_phases(ca);
  for (double p : right_phases(cb)) neighbour_phases.push_back(p);
  const auto mid_phases = right_phases(cm);
  if (!neighbour_phases.empty()) {
    const auto [lo_it, hi_it] = std::minmax_element(neighbour_phases.begin(), neighbour_phases.end());
    for (double p : mid_phases) {
      EXPECT_GE(p, *lo_it - 0.1);
      EXPECT_LE(p, *hi_it + 0.1);
    }
    EXPECT_FALSE(mid_phases.empty());
  }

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

// Plays the grid at each take's label (its cut cycle's parameter) for
// max(4 s, 6 cycles) at 60 Hz, re-analyses the played walk with analyze_clip
// (defaults) and returns |re-analysed - label| per take (worst last printed
// with the take's own estimate). The played walk loops the node's
// interpolated cycle, so this checks that labels describe what the grid
// plays, not only that the builder stored them.
inline std::vector<double> reanalysis_errors(const motion::Database& database, const CaptureGaitReport& report,
                                             const std::vector<CaptureClip>& takes) {
  std::vector<double> errors;
  for (const CaptureClipReport& c : report.clips) {
    std::string error;
    synthesis::MotionWindow w;
    const float p = c.parameter;
    EXPECT_TRUE(synthesis::MotionWindow::Compute(database, 0, {&p, 1}, &w).ok());
    const auto played = play_gait(database, p, p, std::max(4.0, 6.0 * w.duration), 60.0, &error);
    EXPECT_TRUE(played) << error;
    if (!played) return errors;
    auto replay = make_capture("replay", database.skeleton(), *played, takes[0].feet, &error);
    EXPECT_TRUE(replay) << error;
    if (!replay) return errors;
    const ClipAnalysis a = analyze_clip(*replay);
    EXPECT_FALSE(a.rejected) << a.reject_reason;
    const double again = family_parameter(report.family, a);
    std::printf("%s: %s label (cut cycle) %.3f, take %.3f, played at the label re-analyses at %.3f\n",
                c.file.c_str(), gait_parameter_name(report.family), static_cast<double>(c.parameter),
                static_cast<double>(c.take_parameter), again);
    errors.push_back(std::fabs(again - static_cast<double>(c.parameter)));
  }
  return errors;
}

}  // namespace interpose::capture::testing
