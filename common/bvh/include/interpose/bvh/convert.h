#pragma once
// Interpretation of a raw BVH clip (raw.h) as a motion-core figure: a
// motion::Skeleton and one absolute motion::Pose per frame, in metres.
//
// Segment i is raw joint i (file order). Every link is rigid with attach =
// OFFSET * units_to_metres; End Sites become sites named "<joint>_end"
// ("<joint>_end2", ... when a joint has several).
//
// Per frame, joint i's local rotation composes its rotation channels in the
// order listed, angles in degrees: CHANNELS ... Zrotation Xrotation Yrotation
// gives R = Rz * Rx * Ry (the BVH convention, applied to the child's frame).
// Its local translation T (parent frame) depends on the translation rule:
//  - kOffsetPlusChannels: T = OFFSET + (position channel values; 0 when absent).
//    The usual reading (CMU cgspeed, iClone, most exporters).
//  - kChannelsReplaceOffset: a position channel holds the full local
//    translation along its axis (axes without a channel keep OFFSET). Some
//    data sets (Bandai Namco) write every joint this way, with values equal to
//    OFFSET; adding them to OFFSET would double every bone.
//  - kAuto (default): kChannelsReplaceOffset when the clip has non-root joints
//    with position channels and a non-negligible OFFSET (|OFFSET| > 1e-6
//    file units), and at least one and at least half of them have frame-0
//    position values equal to OFFSET within match_tolerance (relative to
//    |OFFSET|, at least 1e-4 file units); otherwise kOffsetPlusChannels. The rule is per clip
//    (Bandai's Hips carries the walk, so its own frame 0 does not match) and
//    applies to every joint with position channels, the root included.
// World pose: root orientation = R, position = T; child: orientation =
// parent * R, position = parent position + parent orientation * T.
//
// Units: BVH files do not say. units_to_metres is taken from the options or
// chosen by a heuristic: the body at frame 0 (the rest pose when there are no
// frames) is laid out and its largest axis-aligned extent E (file units) is
// taken as its size (a standing height or a T-pose arm span, both about 1.7 m
// for an adult). The body is the subtree, joints and End Sites, of the first
// joint from the root down with more than one child (the whole tree if none
// branches): single-child joints above it
// (Bandai's joint_Root, iClone's RL_BoneRoot) may carry the world translation,
// which says nothing of the size. Of the candidate units metre, centimetre,
// millimetre, inch and CMU unit (1/0.45 inch = 0.056444 m, the ASF "length
// 0.45" unit the cgspeed conversions keep) the one whose E * scale is nearest
// 1.7 m in ratio is picked.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "interpose/bvh/raw.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/skeleton.h"

namespace interpose::bvh {

enum class TranslationRule { kAuto, kOffsetPlusChannels, kChannelsReplaceOffset };
std::string_view translation_rule_name(TranslationRule rule);  // "auto", "offset+channels", "channels"

enum class LengthUnit { kMetre, kCentimetre, kMillimetre, kInch, kCmuUnit, kCustom };
std::string_view length_unit_name(LengthUnit unit);  // "m", "cm", "mm", "in", "cmu", "custom"
float length_unit_metres(LengthUnit unit);           // metres per unit; 0 for kCustom

// Guess from a size in file units (see the header comment). size must be > 0.
LengthUnit guess_length_unit(float figure_size_units);

struct ConvertOptions {
  TranslationRule translation = TranslationRule::kAuto;
  // > 0: use this scale (unit reported as the matching LengthUnit, else kCustom).
  // 0: choose by the heuristic.
  float units_to_metres = 0.0f;
  float match_tolerance = 1e-3f;  // kAuto: relative tolerance of frame-0 channels vs OFFSET
};

struct Clip {
  motion::Skeleton skeleton;
  std::vector<motion::Pose> poses;  // one absolute pose per frame, metres
  double frame_time = 0.0;          // seconds
  LengthUnit unit = LengthUnit::kCustom;
  float units_to_metres = 1.0f;     // multiply file lengths by this to get metres
  bool unit_guessed = false;        // true when the heuristic chose the unit
  float figure_extent_units = 0.0f; // largest frame-0 extent, file units (heuristic input)
  TranslationRule translation = TranslationRule::kOffsetPlusChannels;  // resolved, never kAuto
  std::size_t translation_joints_matching = 0;  // kAuto evidence: joints whose frame 0 matched OFFSET
  std::size_t translation_joints_tested = 0;    // ... out of this many candidates

  double fps() const { return 1.0 / frame_time; }
};

// Rest pose of the raw hierarchy in file units: world positions of joints
// (first raw.joints.size()) then End Sites, identity rotations.
std::vector<motion::Vec3> rest_positions(const RawClip& raw);

// Fails (nullopt, *error set) only on an invalid options value or a hierarchy
// the skeleton rejects; a clip from parse() always converts.
std::optional<Clip> convert(const RawClip& raw, const ConvertOptions& options, std::string* error);

// The body's root: the first segment, from segment 0 down, with more than one
// child (segment 0 when none branches). Bandai's joint_Root and iClone's
// RL_BoneRoot are single-child placeholders above the hips; this is the
// segment whose trajectory is the figure's progression (Hips, CC_Base_Hip).
std::size_t body_root(const motion::Skeleton& skeleton);

// Local rotation of joint `joint` at frame f (the composed rotation channels).
motion::Quat local_rotation(const RawClip& raw, std::size_t f, std::size_t joint);

}  // namespace interpose::bvh
