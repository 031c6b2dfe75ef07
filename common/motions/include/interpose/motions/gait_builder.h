#pragma once
// Gait pre-processing (paper section 5, "walk cycle at any slope"): from
// walking takes recorded at several parameter values (slope, speed, turn
// rate), cut one cycle per take from its foot contacts, blend the cycle's ends
// into a seamless loop, resample every cycle to the same sample count with a
// uniform time scaling, and resample the set onto a regular 1-D grid over the
// parameter (one dimension at a time, as the paper's grid resampling). The
// result is a motion::MotionGrid of kind kCycle with per-node durations and
// cycle displacements, ready for Database::Create and synthesis::GaitStepJob.
//
// Skeleton-agnostic: works for the 6-segment tracker figure and for BVH
// skeletons of any size; the only anatomy it needs is two foot points (a site
// or a segment origin, by name) and the root (segment 0).
//
// Conventions of the built cycle (what runtime synthesis relies on):
//  - sample k of n is the pose at cycle time k / n (kWrap: sample n would be
//    sample 0 shifted by the cycle displacement);
//  - positions are relative to the cycle start: the root's horizontal (x, z)
//    position at the start is subtracted, and the height of the lower foot
//    point at the start (y up), so the figure starts at the origin standing on
//    y = foot height;
//  - the displacement is the root's advance over the cycle (world frame);
//  - turning takes (heading change over the cycle >= straight_turn_deg): the
//    start heading (yaw of the root's forward axis) is removed too, so
//    positions, orientations and the displacement are in the frame of the
//    cycle start, and the cycle rotation (the heading change, a yaw about +y)
//    is stored per node in MotionGrid::cycle_rotations. Loop blending then
//    blends towards the take one cycle earlier moved by the rigid motion
//    from the cycle's start to its end. Straight takes keep identity and are
//    built exactly as before turning support (bit for bit).
//
// Cycle detection: a foot is in contact while its speed is below
// contact_speed_fraction times the root's mean horizontal speed; a touchdown
// is a contact start, timed to sub-frame precision by interpolating the speed
// across the threshold. A cycle runs from one touchdown of the left foot to
// the next. The cycle whose blend window fits inside the take (data before its
// start) and that is nearest the middle of the take is used.
//
// Loop blending: over the last blend_fraction of the cycle the pose is
// blended, with a smoothstep weight, from the take itself to the take one
// cycle earlier shifted by the displacement (lerp / slerp, math.h). The
// weight and its derivative reach 1 and 0 at the cycle end, so the end meets
// the start (shifted) in position and in velocity; the seam mismatch before
// and after blending is reported.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/motion/skeleton.h"
#include "interpose/motions/clip.h"

namespace interpose::motions {

// A point fixed in a segment's frame (a foot site, or a segment origin).
struct BodyPoint {
  std::size_t segment = 0;
  motion::Vec3 offset{0.0f};
};

// A site of that name, else the origin of a segment of that name.
std::optional<BodyPoint> find_body_point(const motion::Skeleton& skeleton, const std::string& name, std::string* error);

struct CycleOptions {
  std::string left_foot = "left_foot";    // site or segment name
  std::string right_foot = "right_foot";
  double contact_speed_fraction = 0.2;   // of the root's mean horizontal speed
  double blend_fraction = 0.3;           // of the cycle, blended at its end
  // Turning: the cycle's heading change (yaw about +y of the root segment's
  // forward axis, local +z, between the cycle's start and end) below this
  // counts as straight: identity cycle rotation, poses exactly as without
  // turn handling.
  double straight_turn_deg = 0.5;
  // Store poses relative to the start heading even for a straight cycle
  // (build_gait_grid sets it for every example when any example turns, so
  // all nodes share one frame convention).
  bool heading_relative = false;
};

struct CycleReport {
  std::string clip;
  std::vector<double> left_touchdowns;   // seconds into the take
  std::vector<double> right_touchdowns;
  double start = 0.0, end = 0.0;         // the cut, seconds
  double duration = 0.0;                 // end - start
  motion::Vec3 displacement{0.0f};       // world frame (the take's)
  double turn_deg = 0.0;                 // heading change over the cycle, + = left (towards +x facing +z); 0 if straight
  double right_touchdown_phase = 0.0;    // where the right foot lands in the cycle (about 0.5 for a walk)
  // Seam, largest over segments, before and after loop blending. Position:
  // |end - (start + displacement)| (m). Velocity: the velocity arriving at the
  // end of the loop minus the velocity with which the take arrives at the
  // cycle start (m/s, one sample step): zero for a seamless loop, whose wrap
  // continues exactly as the take continues.
  double seam_position_before = 0.0, seam_position_after = 0.0;
  double seam_velocity_before = 0.0, seam_velocity_after = 0.0;
};

// One loop-blended cycle resampled to sample_count samples (kWrap layout,
// positions relative to the cycle start).
struct CycleMotion {
  std::vector<float> poses;
  std::uint32_t sample_count = 0;
  float duration = 0.0f;
  motion::Vec3 displacement{0.0f};  // in the cycle start's frame (heading removed when heading-relative)
  CycleReport report;
  // Root frame rotation from this cycle's start to the next's (yaw about +y);
  // identity for a straight cycle (MotionGrid::cycle_rotations).
  motion::Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  bool heading_relative = false;  // poses and displacement relative to the start heading
};

// Detects, cuts and loop-blends one cycle of `clip`. sample_count 0 uses the
// cycle's own frame count (rounded up). Errors name the clip and the cause
// (no contacts, fewer than two left touchdowns, no cycle with room for the
// blend window, a non-moving root).
std::optional<CycleMotion> cut_cycle(const motion::Skeleton& skeleton, const Clip& clip, const CycleOptions& options,
                                     std::uint32_t sample_count, std::string* error);

// The touchdown times of one foot point (seconds), as cut_cycle finds them:
// the per-frame foot speed (finite difference between consecutive frames)
// falls below speed_threshold (m/s; the time interpolated linearly between
// the two speed samples). Hysteresis: after a touchdown the foot counts as in
// contact until its speed rises above release_factor x speed_threshold, and
// no touchdown is reported before that lift-off, so stance jitter that
// crosses the threshold several times gives one touchdown, not many. A take
// that starts in contact (first speed below the threshold) reports no
// touchdown until the foot has lifted off. release_factor >= 1 (1 = no
// hysteresis, the detector before 2026-12-24); default kContactReleaseFactor.
inline constexpr double kContactReleaseFactor = 2.0;
std::vector<double> touchdown_times(const Clip& clip, const BodyPoint& foot, double speed_threshold,
                                    double release_factor = kContactReleaseFactor);

// What a walking take's parameter could be, measured from its trajectories
// (for real capture, whose clips carry no slope / speed label):
//  - speed: mean horizontal root speed over the take;
//  - slope: rise over run of the footprints (the foot points' positions at
//    their touchdowns), fitted by least squares along the walking direction;
//  - turn rate: change of the walking direction (the root's horizontal
//    velocity heading) between the first and last cycle, per second
//    (positive = turning left, towards +x when facing +z).
struct GaitMeasures {
  double speed_m_s = 0.0;
  double slope_deg = 0.0;
  double turn_rate_deg_s = 0.0;
  std::size_t footprints = 0;
};
std::optional<GaitMeasures> measure_gait(const motion::Skeleton& skeleton, const Clip& clip,
                                         const CycleOptions& options, std::string* error);

struct GaitExample {
  const Clip* clip = nullptr;
  float parameter = 0.0f;  // e.g. slope in degrees; values may be irregular but must be distinct
};

struct GaitGridOptions {
  std::string grid_name = "walk";
  std::string parameter_name = "slope_deg";
  CycleOptions cycle;
  std::uint32_t sample_count = 0;  // 0: the longest cycle's frame count (paper: longest of the set)
  std::uint32_t grid_nodes = 0;    // 0: one node per example; nodes span [min, max] parameter
};

struct GaitGridReport {
  std::vector<CycleReport> cycles;  // in the order of the examples
  std::vector<float> node_parameters;
};

// Builds the kCycle grid. Fails on fewer than two examples, a null or invalid
// clip, clips whose segment count differs from the skeleton's, duplicate
// parameter values, or any cut_cycle failure (the message names the example).
std::optional<motion::MotionGrid> build_gait_grid(const motion::Skeleton& skeleton,
                                                  std::span<const GaitExample> examples,
                                                  const GaitGridOptions& options, GaitGridReport* report,
                                                  std::string* error);

}  // namespace interpose::motions
