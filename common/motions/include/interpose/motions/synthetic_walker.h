#pragma once
// The built-in synthetic actor for gait: the tracker figure (tracker_figure.h:
// y up, x left, z forward, metres) walking straight ahead (+z) up or down a
// plane of a given slope. It stands in for the paper's motion capture of five
// slopes until real capture is imported, and exercises the whole gait
// pipeline: its takes hold more than one cycle, start at an arbitrary phase
// and do not repeat exactly, so cycles must be cut and loop-blended.
//
// How a pose is made (all deterministic; the seed only picks the start phase
// and the phases of slow perturbations):
//  - Timing: cycle duration T and step length L depend on the slope s
//    (degrees) monotonically, as in real walking: uphill shorter steps and a
//    longer cycle, T = 1.10 + 0.006 s seconds, L = 0.66 - 0.004 s metres
//    (stride 2 L per cycle). Phase = t / T + start phase.
//  - Feet (ankle sites): each foot is planted for 60 % of the cycle (left
//    lands at phase 0, right at 0.5) on the ground plane y = z tan(s), 0.6 L
//    ahead of the hips at touchdown, and swings to the next footprint with a
//    cosine ease and a 7 cm lift.
//  - Hips: advance at the stride rate; their height above the ground under
//    them is the largest that keeps both legs at most 97 % extended at the
//    stance extremes on that slope, minus a 1.2 cm vertical bob twice per
//    cycle; 2 cm lateral sway; +-4 degrees of pelvic yaw.
//  - Legs: two-link analytic IK (thigh and shin 0.45 m) from the hip points
//    to the ankle targets with the knee bending forward in the pelvis'
//    sagittal plane; the lower leg's -y axis points knee -> ankle.
//  - Torso: leans forward 0.06 rad plus half the slope angle (back when going
//    downhill), counter-rotates 80 % of the pelvic yaw.
//  - Arms: swing +-0.35 rad about the shoulder in counter-phase to the legs
//    (left arm forward when the right leg is), elbows flexed 0.3-0.5 rad,
//    slightly abducted.
//  - So the ends of a take do not match: the arm swing grows 25 % over the
//    take, and slow seeded sinusoids (0.2-0.7 Hz, 0.03 rad) perturb the arm
//    swing, torso lean and twist.
// Every frame satisfies the figure's limb lengths exactly (it is built by
// forward kinematics on the tracker figure's links).

#include <cstdint>
#include <optional>
#include <string>

#include "interpose/motion/database.h"
#include "interpose/motions/clip.h"
#include "interpose/motions/gait_builder.h"

namespace interpose::motions {

struct WalkerOptions {
  double slope_deg = 0.0;      // within [-20, 20]
  double seconds = 4.0;        // take length, > 2 cycles
  double frame_rate_hz = 60.0;
  std::uint32_t seed = 1;
};

struct WalkerGait {
  double cycle_seconds = 0.0;  // T
  double step_length_m = 0.0;  // L (half the stride)
  double hips_height_m = 0.0;  // above the ground under the hips, at its lowest
};

// The nominal gait the walker uses on a slope.
WalkerGait walker_gait(double slope_deg);

// One take on the tracker figure. Throws std::invalid_argument on options
// out of range (slope outside [-20, 20], seconds < 2.5 cycles, rate <= 0).
Clip synthesize_walk(const WalkerOptions& options);

// The five slopes of the built-in gait set.
inline constexpr double kWalkerSlopesDeg[5] = {-15.0, -7.5, 0.0, 7.5, 15.0};

// The built-in gait database: one take per slope of kWalkerSlopesDeg (4 s at
// 60 Hz, seeds 1..5), cut, loop-blended and gridded by build_gait_grid into
// one kCycle grid named "walk" over "slope_deg" on the tracker figure.
// *report (optional) receives the per-take cycle reports.
inline constexpr const char* kWalkGridName = "walk";
std::optional<motion::Database> synthetic_gait_database(GaitGridReport* report, std::string* error);

}  // namespace interpose::motions
