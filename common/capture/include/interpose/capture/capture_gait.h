#pragma once
// Parameterized gaits from real capture: walking takes at several speeds,
// turning rates or slopes, analysed (capture_clip.h), cut, loop-blended and
// gridded by the same builder as the synthetic gait
// (motions::build_gait_grid), into a motion::Database of one skeleton and
// one kCycle grid that synthesis::GaitStepJob plays.
//
// Preparation of each take before the builder sees it:
//  - the walking section only (standing, trimmed messy frames removed);
//  - the skeleton must match the first take's: the same joint names with the
//    same parent names (a take whose joints are listed in another order is
//    reordered to the first take's order), and every rest translation within
//    bone_tolerance_m; else the build fails naming the file and the joint;
//  - heading aligned: the take is rotated about the vertical axis through the
//    origin so that the root's chord over the cycle the builder will cut
//    points along +z (takes are recorded walking in any direction; the grid
//    interpolates world positions, which needs a common heading). The cycle
//    is found with motions::cut_cycle on the section, as the builder does.
//    (When any cycle turns, the builder re-expresses every cycle in its
//    start heading frame, which makes this alignment redundant but harmless.)
//  - turning takes: the builder stores each turning cycle relative to its
//    start position and heading with its heading change in
//    MotionGrid::cycle_rotations, and GaitStepJob composes the rotations, so
//    playback turns at the interpolated rate. Optionally (straighten_turns,
//    family kTurn) takes are straightened instead: the heading change at the
//    estimated rate is removed first (turn_heading with the opposite rate,
//    about mid-section), the grid then plays a straight walk with the turning
//    gait's body mechanics and turn_heading(played, +rate) re-applies the
//    turn offline. That was the only way before cycle rotations existed
//    (measured on Bandai without either: 0.37-0.47 m loop seams, the played
//    right foot sliding ~1.2 m/s during stance).
// The grid parameter of each take (its label) is measured on the cycle the
// builder cuts, not on the whole take (cycle_family_parameter): playback loops
// that cycle, so a gait synthesized at a label re-analyses (analyze_clip) to
// the label. The take's own estimate is reported next to it
// (take_parameter). Why: on CMU 74 the whole-section footprint fit of
// 74_16 says 8.9 deg, its mid-ramp cut cycle climbs more steeply, and a slope
// grid labelled by take played at 8 deg re-analysed at 11.1 deg (likewise a
// turn grid asked for 25 deg/s walked at 31.9). Labels are irregular; the
// builder resamples onto a regular grid over [min, max]. grid_nodes 0 picks
// a spacing of at most 0.4 x the smallest gap between takes (2..65 nodes), so
// that a value between two adjacent takes lies between nodes interpolated
// from those two takes (with one node per take, a node between takes a and b
// next to one between b and c lets the duration at a value between a and b
// leave [a, b]: measured 0.6804 s between CMU 74_14 and 74_16's 0.5788 /
// 0.6783 s).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "interpose/capture/capture_clip.h"
#include "interpose/motion/database.h"
#include "interpose/motions/gait_builder.h"

namespace interpose::capture {

enum class GaitFamily { kSpeed, kTurn, kSlope };
const char* gait_family_name(GaitFamily family);       // "speed", "turn", "slope"
const char* gait_parameter_name(GaitFamily family);    // "speed_m_s", "turn_rate_deg_s", "slope_deg"
const char* gait_grid_name(GaitFamily family);         // "walk_speed", "walk_turn", "walk_slope"
std::optional<GaitFamily> parse_gait_family(const std::string& text);  // "speed" | "turn" | "slope"

struct CaptureGaitOptions {
  AnalysisOptions analysis;
  double blend_fraction = 0.3;     // motions::CycleOptions
  std::uint32_t sample_count = 0;  // 0: the longest cycle's frame count
  std::uint32_t grid_nodes = 0;    // 0: from the smallest gap between takes (see above)
  float bone_tolerance_m = 0.01f;  // rest translation difference allowed between takes
  bool straighten_turns = false;   // kTurn: straighten takes instead of per-cycle rotations (see above)
};

struct CaptureClipReport {
  std::string file;
  std::size_t source_frames = 0;
  std::size_t first_frame = 0, last_frame = 0;  // section used (source frames, inclusive)
  std::vector<std::string> trims;               // one line per trimmed range, with why
  float parameter = 0.0f;                       // grid parameter: measured on the cut cycle (see above)
  float take_parameter = 0.0f;                  // the take's estimate (family_parameter of analysis)
  ClipAnalysis analysis;
  double heading_aligned_deg = 0.0;             // rotation applied about +y
  double straightened_deg_s = 0.0;              // turn rate removed (kTurn), deg/s
  double cycle_duration_s = 0.0;                // of the cycle the builder cut
  double step_length_m = 0.0;                   // half the cut cycle's horizontal displacement
  double seam_position_before_m = 0.0, seam_position_after_m = 0.0;
};

struct CaptureGaitReport {
  GaitFamily family = GaitFamily::kSpeed;
  std::vector<CaptureClipReport> clips;         // in input order
  motions::GaitGridReport grid;
  std::vector<std::string> notes;               // skeleton reordering, bone differences
};

// The parameter a family reads from an analysis (speed, turn rate or slope).
float family_parameter(GaitFamily family, const ClipAnalysis& analysis);

// The family's parameter of one cut cycle, as analyze_clip measures it on a
// walk that loops the cycle: speed = horizontal displacement / duration (m/s);
// turn rate = the cycle's heading change (rotation about +y, positive = left)
// / duration (deg/s); slope = atan(rise / horizontal displacement) (deg).
float cycle_family_parameter(GaitFamily family, const motions::CycleMotion& cycle);

// Builds the database. Fails (nullopt, *error naming the file) on fewer than
// two takes, a rejected take (its reason), mismatching skeletons, equal
// estimated parameters, a builder failure.
std::optional<motion::Database> build_capture_gait(GaitFamily family, std::span<const CaptureClip> takes,
                                                   const CaptureGaitOptions& options, CaptureGaitReport* report,
                                                   std::string* error);

// The three families (CMU 007 slow / normal / brisk; Bandai straight / left /
// right; CMU 74 level and slopes), thin wrappers over build_capture_gait.
std::optional<motion::Database> build_speed_gait(std::span<const CaptureClip> takes, const CaptureGaitOptions& options,
                                                 CaptureGaitReport* report, std::string* error);
std::optional<motion::Database> build_turn_gait(std::span<const CaptureClip> takes, const CaptureGaitOptions& options,
                                                CaptureGaitReport* report, std::string* error);
std::optional<motion::Database> build_slope_gait(std::span<const CaptureClip> takes, const CaptureGaitOptions& options,
                                                 CaptureGaitReport* report, std::string* error);

// Plays the database's grid at a fixed parameter with synthesis::GaitStepJob
// for `cycles` cycles at frame_rate_hz (first frame at phase 0), as world
// poses; or, for a sweep, with the parameter moving linearly from `from` to
// `to` over the frames. Fails on a database without a kCycle grid or a job
// failure (its message).
std::optional<motions::Clip> play_gait(const motion::Database& database, float from, float to, double seconds,
                                       double frame_rate_hz, std::string* error);

// Turns a clip's heading at a constant rate about the vertical (rad/s,
// positive = left), zero at reference_seconds: each frame's root horizontal
// step is turned by the heading at mid-step and re-integrated from the first
// frame's root, and every segment keeps its offset from the root turned by
// the frame's heading. With -rate it straightens a walk turning at `rate`;
// applied with +rate to the result it restores the walk (up to float
// rounding).
void turn_heading(motions::Clip& clip, double rate_rad_s, double reference_seconds);

// Largest per-frame displacement of any segment origin over a sequence of
// poses (metres).
double max_frame_displacement(const motions::Clip& clip);

}  // namespace interpose::capture
