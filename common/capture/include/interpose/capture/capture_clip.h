#pragma once
// Walking takes from real motion capture, prepared for the gait builder
// (interpose/motions/gait_builder.h), and what can be measured from them.
//
// A CaptureClip is one take as world poses (metres, y up, the BVH world frame)
// on a skeleton re-rooted at the body root (bvh::body_root: single-child
// placeholders above the hips such as Bandai's joint_Root and iClone's
// RL_BoneRoot are dropped, so takes of one rig exported with and without that
// placeholder share a skeleton), with the two foot points the gait builder
// needs, named by a per-rig heuristic or given explicitly.
//
// analyze_clip then:
//  - checks for messy frames: a non-finite or invalid pose, and jumps of the
//    body root or of any other segment (bvh::find_position_jumps per
//    segment: the CMU 74 takes swing the right arm ~0.1 m per 1/120 s frame
//    over frames 0-4, out of their first pose). Bad frames within edge_frames of
//    either end are trimmed (each trim is a report line naming the frames and
//    why); a bad frame further inside rejects the clip with a message naming
//    the file and the frame. Nothing is ever silently used.
//  - finds the walking section: the longest run of frames whose body-root
//    horizontal speed (central difference over +-speed_window_s / 2) is at
//    least walk_speed_m_s, gaps shorter than bridge_s bridged. Standing at the
//    start of CMU 74 and 131 takes falls outside it. A section shorter than
//    min_walk_s rejects the clip ("too short").
//  - detects foot touchdowns in the section (motions::touchdown_times with
//    the gait builder's threshold: contact_speed_fraction x mean root speed)
//    and measures, over whole cycles (one left touchdown to the next):
//      speed      = sum of per-cycle horizontal root chords / sum of cycle times (m/s);
//      turn rate  = least-squares slope over time of the heading of those
//                   chords (atan2(dx, dz), unwrapped), deg/s, positive =
//                   turning left (counter-clockwise seen from above, +z towards +x);
//      slope      = atan of the least-squares rise of the footprints (the
//                   foot point at its slowest frame within 0.3 s after each
//                   touchdown) over the horizontal distance the root has
//                   walked (degrees, positive = uphill);
//      root slope = atan(root rise / root horizontal path length) over the
//                   section, degrees (a cross-check, sensitive to posture);
//      cycle duration = median left-foot touchdown interval (s);
//      step length    = mean cycle chord / 2 (m).
//
// Offline code: allocates freely. Errors and report lines name the file.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "interpose/bvh/convert.h"
#include "interpose/motion/skeleton.h"
#include "interpose/motions/clip.h"

namespace interpose::capture {

// Explicit foot points (site or segment names); empty = find them by name.
struct FootNames {
  std::string left;
  std::string right;
};

// The foot points of a skeleton. Each non-empty override must name a site or
// segment (else an error naming it). Otherwise the first segment matching, in
// this order, is used: the rigs' own names (CMU cgspeed LeftFoot / lFoot /
// LeftAnkle, iClone CC_Base_L_Foot, Bandai Foot_L, the tracker figure's
// left_foot site), then any segment whose lower-cased name contains "foot"
// or "ankle" and a left marker ("left", "_l", "l_", a leading 'l' followed by
// an upper-case letter); the same for the right. Fails with a message listing
// what was tried when a foot is not found.
std::optional<FootNames> find_feet(const motion::Skeleton& skeleton, const FootNames& override_names,
                                   std::string* error);

struct CaptureClip {
  std::string file;                    // source name (messages, reports)
  motion::Skeleton skeleton;           // re-rooted at the body root
  motions::Clip clip;                  // world poses on `skeleton`, metres
  FootNames feet;                      // resolved foot point names
  std::vector<std::string> dropped_segments;  // placeholders removed above the body root
  double source_units_to_metres = 1.0;
};

// Re-roots a skeleton and its poses at `root` (a segment index): keeps the
// subtree of `root` in index order, root first with parent -1 and attach 0,
// and the sites of kept segments. poses: world poses of the full skeleton.
// Fails on a root out of range or a pose count mismatch.
std::optional<CaptureClip> reroot(const std::string& file, const motion::Skeleton& skeleton,
                                  const motions::Clip& clip, std::size_t root, std::string* error);

struct LoadOptions {
  bvh::ConvertOptions convert;  // translation rule and units (auto by default)
  FootNames feet;               // explicit foot names (empty = heuristic)
};

// Parses and converts a BVH file (bvh/raw.h, bvh/convert.h), re-roots it at
// bvh::body_root and resolves the feet. Errors: "file:line: ..." from the
// parser, or conversion / foot errors naming the file.
std::optional<CaptureClip> load_capture(const std::filesystem::path& path, const LoadOptions& options,
                                        std::string* error);
// The same for a clip already in memory (synthetic tests, other importers):
// re-rooted at bvh::body_root of `skeleton`.
std::optional<CaptureClip> make_capture(const std::string& file, const motion::Skeleton& skeleton,
                                        const motions::Clip& clip, const FootNames& feet, std::string* error);

struct AnalysisOptions {
  double walk_speed_m_s = 0.25;        // body-root horizontal speed that counts as walking
  double speed_window_s = 0.5;         // smoothing window of that speed
  double bridge_s = 0.3;               // slower gaps shorter than this stay inside the section
  double min_walk_s = 1.0;             // a shorter walking section rejects the clip
  std::size_t edge_frames = 5;         // bad frames this close to an end are trimmed, else rejected
  float jump_max_speed_m_s = 12.0f;    // bvh::JumpOptions
  float jump_median_factor = 10.0f;
  // Foot contact: foot speed below this fraction of the mean root speed (as
  // motions::CycleOptions, and passed to the gait builder). Higher than the
  // builder's 0.2 default because a real ankle keeps moving during stance as
  // the foot rolls (measured on CMU 74 at 30 Hz: stance speeds up to 0.7 m/s
  // at a 1.4 m/s walk, swing peaks 3-7 m/s); 0.2 splits one stance into
  // several "touchdowns". 0.7 gave one touchdown per step on every walking
  // take of ../shared/mocap (BENCHMARKS.md, "Gaits from real capture").
  double contact_speed_fraction = 0.7;
  // The walking section is resampled (motions::resample_span, exact lerp /
  // slerp) to this rate when the take's rate is higher; 0 keeps the take's
  // rate. Why: touchdowns are found from per-frame foot speeds
  // (motions::touchdown_times, also inside the gait builder), and at 60-120 Hz
  // marker jitter during stance crosses the contact threshold many times per
  // step (measured: CMU 74 at 120 Hz gave a 0.03 s "cycle", at 60 Hz 0.2 s);
  // at 30 Hz with the threshold below, one touchdown per step.
  double section_rate_hz = 30.0;
};

enum class IssueKind { kRootJump, kSegmentJump, kInvalidPose, kStanding, kTooShort, kFewCycles };
const char* issue_kind_name(IssueKind kind);  // "root_jump", "segment_jump", "invalid_pose", "standing", "too_short", "few_cycles"

struct ClipIssue {
  IssueKind kind = IssueKind::kRootJump;
  std::size_t frame = 0;   // source frame concerned (first frame of the range for trims)
  bool trimmed = false;    // the frames were cut off (not an error)
  std::string message;     // "file: frame 1: body root jumps 2.10 m from frame 0; frames 0..0 trimmed"
};

struct ClipAnalysis {
  std::string file;
  std::size_t source_frames = 0;
  double frame_rate_hz = 0.0;
  std::size_t first_frame = 0, last_frame = 0;   // walking section used, source frames, inclusive
  double section_rate_hz = 0.0;                  // rate of walking_section() (the take's or resampled)
  std::vector<ClipIssue> issues;                 // trims and anomalies, in frame order
  bool rejected = false;
  std::string reject_reason;                     // names the file and frame when rejected
  double speed_m_s = 0.0;
  double turn_rate_deg_s = 0.0;
  double slope_deg = 0.0;
  double root_slope_deg = 0.0;
  double cycle_duration_s = 0.0;
  double step_length_m = 0.0;
  std::size_t left_touchdowns = 0, right_touchdowns = 0, cycles = 0;

  std::size_t frames_used() const { return rejected ? 0 : last_frame - first_frame + 1; }
};

// Analyses a take. Never fails: a clip that cannot be used comes back with
// rejected = true and the reason.
ClipAnalysis analyze_clip(const CaptureClip& capture, const AnalysisOptions& options = {});

// The frames [analysis.first_frame, analysis.last_frame] of the take,
// resampled to analysis.section_rate_hz (what the estimates and the gait
// builders use; time 0 = first_frame). analysis must come from
// analyze_clip(capture) and not be rejected.
motions::Clip walking_section(const CaptureClip& capture, const ClipAnalysis& analysis);

}  // namespace interpose::capture
