// Conversion of raw BVH clips to skeleton + absolute poses: rotation order,
// the translation rule, units, End Sites, and position-jump detection.
#include <gtest/gtest.h>

#include "interpose/bvh/convert.h"
#include "interpose/bvh/discontinuity.h"
#include "interpose_test_helpers.h"

namespace interpose::bvh {
namespace {

using interpose::testing::QuatNear;
using interpose::testing::VecNear;
using motion::Quat;
using motion::Vec3;

RawClip parse_or_die(const std::string& text) {
  ParseError error;
  std::optional<RawClip> clip = parse(text, "test.bvh", &error);
  EXPECT_TRUE(clip) << error.to_string();
  return clip ? std::move(*clip) : RawClip{};
}

Clip convert_or_die(const RawClip& raw, ConvertOptions options = {}) {
  std::string error;
  std::optional<Clip> clip = convert(raw, options, &error);
  EXPECT_TRUE(clip) << error;
  if (!clip) throw std::runtime_error(error);
  return std::move(*clip);
}

// Root with rotation channels listed as `order`, child 1 unit up, one frame.
std::string two_joint(const std::string& order, const std::string& values) {
  return "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nJOINT a\n{\nOFFSET 0 0 0\n"
         "CHANNELS 2 " + order + "\nJOINT b\n{\nOFFSET 0 1 0\nEnd Site\n{\nOFFSET 0 0 2\n}\n}\n}\n}\n"
         "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 " + values + "\n";
}

TEST(BvhConvert, RotationChannelsComposeInListedOrder) {
  ConvertOptions metres;
  metres.units_to_metres = 1.0f;
  // Zrotation 90 then Xrotation 90: R = Rz(90) Rx(90).
  // Rx(90) (0,1,0) = (0,0,1); Rz(90) (0,0,1) = (0,0,1): b at (0,0,1).
  const Clip zx = convert_or_die(parse_or_die(two_joint("Zrotation Xrotation", "90 90")), metres);
  EXPECT_TRUE(VecNear(zx.poses[0].position(2), Vec3(0, 0, 1), 1e-6f));
  // Xrotation 90 then Zrotation 90: R = Rx(90) Rz(90).
  // Rz(90) (0,1,0) = (-1,0,0); Rx(90) (-1,0,0) = (-1,0,0): b at (-1,0,0).
  const Clip xz = convert_or_die(parse_or_die(two_joint("Xrotation Zrotation", "90 90")), metres);
  EXPECT_TRUE(VecNear(xz.poses[0].position(2), Vec3(-1, 0, 0), 1e-6f));
  // Orientation equals the product of axis rotations in listed order.
  const Clip yz = convert_or_die(parse_or_die(two_joint("Yrotation Zrotation", "30 -50")), metres);
  const Quat expected = glm::angleAxis(glm::radians(30.0f), Vec3(0, 1, 0)) * glm::angleAxis(glm::radians(-50.0f), Vec3(0, 0, 1));
  EXPECT_TRUE(QuatNear(yz.poses[0].orientation(1), expected, 1e-6f));
  EXPECT_TRUE(QuatNear(local_rotation(parse_or_die(two_joint("Yrotation Zrotation", "30 -50")), 0, 1), expected, 1e-6f));
  // The End Site (0,0,2) of b: b has identity local rotation, so its world
  // offset is R (0,0,2): for Rz(90) Rx(90): Rx(90) (0,0,2) = (0,-2,0); Rz(90) (0,-2,0) = (2,0,0), so the site is at b + (2,0,0) = (2,0,1).
  ASSERT_EQ(zx.skeleton.sites().size(), 1u);
  EXPECT_EQ(zx.skeleton.sites()[0].name, "b_end");
  EXPECT_TRUE(VecNear(motion::transform_point(zx.poses[0], 2, zx.skeleton.sites()[0].offset), Vec3(2, 0, 1), 1e-6f));
}

// A figure in the Bandai style: every joint 6 channels whose positions equal
// the OFFSETs, except Hips, which carries the walk (like the real data).
const char* const kAbsoluteStyle =
    "HIERARCHY\nROOT Root\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "JOINT Hips\n{\nOFFSET 0 90 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "JOINT Spine\n{\nOFFSET 0 20 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "JOINT Head\n{\nOFFSET 0 50 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "End Site\n{\nOFFSET 0 10 0\n}\n}\n}\n"
    "JOINT Thigh\n{\nOFFSET 10 -5 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "JOINT Shin\n{\nOFFSET 0 -42 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "End Site\n{\nOFFSET 0 -43 0\n}\n}\n}\n}\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
    "0 0 0 0 0 0  5 91 300 0 0 0  0 20 0 0 0 0  0 50 0 0 0 0  10 -5 0 0 0 0  0 -42 0 0 0 0\n"
    "0 0 0 0 0 0  6 91 310 0 0 0  0 20 0 0 0 0  0 50 0 0 0 0  10 -5 0 0 0 0  0 -42 0 0 0 0\n";

TEST(BvhConvert, AutoDetectsChannelsThatReplaceOffset) {
  const RawClip raw = parse_or_die(kAbsoluteStyle);
  const Clip clip = convert_or_die(raw);
  EXPECT_EQ(clip.translation, TranslationRule::kChannelsReplaceOffset);
  EXPECT_EQ(clip.translation_joints_tested, 5u);   // Hips, Spine, Head, Thigh, Shin
  EXPECT_EQ(clip.translation_joints_matching, 4u);  // all but Hips
  EXPECT_EQ(clip.unit, LengthUnit::kCentimetre);    // frame-0 extent: foot 1 to head top 171 units
  EXPECT_NEAR(clip.figure_extent_units, 170.0f, 1e-3f);
  EXPECT_TRUE(clip.unit_guessed);
  // Hips = channels (5, 91, 300) cm, not OFFSET + channels (5, 181, 300).
  EXPECT_TRUE(VecNear(clip.poses[0].position(1), Vec3(0.05f, 0.91f, 3.0f), 1e-6f));
  // Spine = Hips + (0, 20, 0) cm: one bone length, not two.
  EXPECT_TRUE(VecNear(clip.poses[0].position(2), Vec3(0.05f, 1.11f, 3.0f), 1e-6f));
  // Head end site at 0.91 + 0.2 + 0.5 + 0.1 = 1.71 m.
  EXPECT_TRUE(VecNear(motion::transform_point(clip.poses[0], 3, clip.skeleton.sites()[0].offset), Vec3(0.05f, 1.71f, 3.0f), 1e-6f));
  // Shin end site (foot) at 0.91 - 0.05 - 0.42 - 0.43 = 0.01 m.
  EXPECT_NEAR(motion::transform_point(clip.poses[1], 5, clip.skeleton.sites()[1].offset).y, 0.01f, 1e-6f);
  EXPECT_TRUE(VecNear(clip.poses[1].position(1), Vec3(0.06f, 0.91f, 3.1f), 1e-6f));

  // Forcing the additive reading doubles the bones, as some loaders do.
  ConvertOptions additive;
  additive.translation = TranslationRule::kOffsetPlusChannels;
  const Clip doubled = convert_or_die(raw, additive);
  EXPECT_EQ(doubled.translation, TranslationRule::kOffsetPlusChannels);
  EXPECT_TRUE(VecNear(doubled.poses[0].position(1), Vec3(0.05f, 1.81f, 3.0f), 1e-6f));
  EXPECT_NEAR(glm::length(doubled.poses[0].position(2) - doubled.poses[0].position(1)), 0.4f, 1e-6f);
}

TEST(BvhConvert, AutoKeepsTheAdditiveReadingForOrdinaryFiles) {
  // A non-root joint with small animated position channels: offset + channels.
  const std::string text =
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nJOINT a\n{\nOFFSET 0 100 0\n"
      "CHANNELS 3 Xposition Yposition Zposition\nEnd Site\n{\nOFFSET 0 70 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n"
      "1 2 3 0 -5 0\n";
  const RawClip raw = parse_or_die(text);
  const Clip clip = convert_or_die(raw);
  EXPECT_EQ(clip.translation, TranslationRule::kOffsetPlusChannels);
  EXPECT_EQ(clip.translation_joints_tested, 1u);
  EXPECT_EQ(clip.translation_joints_matching, 0u);
  // Root: OFFSET (0,0,0) + (1,2,3); a: root + (0,100,0) + (0,-5,0) = (1, 97, 3) cm.
  EXPECT_TRUE(VecNear(clip.poses[0].position(0), Vec3(0.01f, 0.02f, 0.03f), 1e-6f));
  EXPECT_TRUE(VecNear(clip.poses[0].position(1), Vec3(0.01f, 0.97f, 0.03f), 1e-6f));
  // Explicit rule: the channels replace OFFSET: a = (1,2,3) + (0,-5,0).
  ConvertOptions replace;
  replace.translation = TranslationRule::kChannelsReplaceOffset;
  replace.units_to_metres = 0.01f;  // the figure is now 10 units tall: the guess would differ
  const Clip replaced = convert_or_die(raw, replace);
  EXPECT_TRUE(VecNear(replaced.poses[0].position(1), Vec3(0.01f, -0.03f, 0.03f), 1e-6f));
  // Root-only position channels (CMU style): nothing to test, additive.
  const Clip cmu = convert_or_die(parse_or_die(two_joint("Zrotation Xrotation", "0 0")));
  EXPECT_EQ(cmu.translation, TranslationRule::kOffsetPlusChannels);
  EXPECT_EQ(cmu.translation_joints_tested, 0u);
}

TEST(BvhConvert, SkeletonMirrorsTheHierarchy) {
  const Clip clip = convert_or_die(parse_or_die(kAbsoluteStyle));
  const motion::Skeleton& s = clip.skeleton;
  ASSERT_EQ(s.segment_count(), 6u);
  EXPECT_EQ(s.segment(4).name, "Thigh");
  EXPECT_EQ(s.segment(4).parent, 1);
  EXPECT_EQ(s.segment(4).link, motion::LinkKind::kRigid);
  EXPECT_TRUE(VecNear(s.segment(4).attach, Vec3(0.1f, -0.05f, 0.0f), 1e-7f));
  ASSERT_EQ(s.sites().size(), 2u);
  EXPECT_EQ(s.sites()[1].name, "Shin_end");
  EXPECT_EQ(s.sites()[1].segment, 5);
  EXPECT_TRUE(VecNear(s.sites()[1].offset, Vec3(0, -0.43f, 0), 1e-7f));
  EXPECT_EQ(clip.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.0333333);
  for (const motion::Pose& p : clip.poses) EXPECT_EQ(motion::validate_pose(p), nullptr);
}

TEST(BvhConvert, BodyRootSkipsSingleChildPlaceholders) {
  // Root -> Hips -> {Spine, Thigh}: the body starts at Hips.
  EXPECT_EQ(body_root(convert_or_die(parse_or_die(kAbsoluteStyle)).skeleton), 1u);
  // An unbranched chain: segment 0.
  EXPECT_EQ(body_root(convert_or_die(parse_or_die(two_joint("Zrotation Xrotation", "0 0"))).skeleton), 0u);
}

TEST(BvhConvert, UnitsGuessAndOverride) {
  EXPECT_EQ(guess_length_unit(1.75f), LengthUnit::kMetre);
  EXPECT_EQ(guess_length_unit(172.0f), LengthUnit::kCentimetre);
  EXPECT_EQ(guess_length_unit(1720.0f), LengthUnit::kMillimetre);
  EXPECT_EQ(guess_length_unit(68.0f), LengthUnit::kInch);
  EXPECT_EQ(guess_length_unit(30.0f), LengthUnit::kCmuUnit);  // 30 x 0.0564 = 1.69 m
  EXPECT_NEAR(length_unit_metres(LengthUnit::kCmuUnit), 0.0254f / 0.45f, 1e-9f);
  EXPECT_EQ(length_unit_name(LengthUnit::kCmuUnit), "cmu");

  const RawClip raw = parse_or_die(kAbsoluteStyle);
  ConvertOptions options;
  options.units_to_metres = 0.0254f;
  const Clip inches = convert_or_die(raw, options);
  EXPECT_EQ(inches.unit, LengthUnit::kInch);
  EXPECT_FALSE(inches.unit_guessed);
  EXPECT_NEAR(inches.poses[0].position(1).y, 91 * 0.0254f, 1e-6f);
  options.units_to_metres = 0.5f;
  EXPECT_EQ(convert_or_die(raw, options).unit, LengthUnit::kCustom);
  options.units_to_metres = -1.0f;
  std::string error;
  EXPECT_FALSE(convert(raw, options, &error));
  EXPECT_NE(error.find("test.bvh: units_to_metres must be finite and >= 0"), std::string::npos) << error;
  // A zero-size rest pose cannot be guessed.
  const RawClip point = parse_or_die("HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 1\n");
  EXPECT_FALSE(convert(point, {}, &error));
  EXPECT_NE(error.find("cannot guess units"), std::string::npos) << error;
  options.units_to_metres = 1.0f;
  EXPECT_TRUE(convert(point, options, &error));
}

TEST(BvhConvert, RestPositionsAccumulateOffsets) {
  const std::vector<Vec3> rest = rest_positions(parse_or_die(kAbsoluteStyle));
  ASSERT_EQ(rest.size(), 8u);
  EXPECT_EQ(rest[3], Vec3(0, 160, 0));   // Head: 90 + 20 + 50
  EXPECT_EQ(rest[5], Vec3(10, 43, 0));   // Shin: 90 - 5 - 42
  EXPECT_EQ(rest[7], Vec3(10, 0, 0));    // Shin end: 43 - 43
}

std::vector<motion::Pose> moving_poses(std::size_t n, float step, std::size_t jump_frame, float jump) {
  std::vector<motion::Pose> poses;
  float x = 0.0f;
  for (std::size_t f = 0; f < n; ++f) {
    x += (f == jump_frame) ? jump : (f > 0 ? step : 0.0f);
    motion::Pose p(2);
    p.set_position(0, Vec3(x, 1.0f, 0.0f));
    p.set_position(1, Vec3(0.0f));
    poses.push_back(std::move(p));
  }
  return poses;
}

TEST(BvhPositionJumps, ReportsTeleportsOnly) {
  // Walking 1.2 m/s at 60 fps: 0.02 m per frame; a 2 m teleport at frame 1.
  const auto jumpy = moving_poses(100, 0.02f, 1, 2.0f);
  const auto jumps = find_position_jumps(jumpy, 1.0 / 60.0);
  ASSERT_EQ(jumps.size(), 1u);
  EXPECT_EQ(jumps[0].frame, 1u);
  EXPECT_NEAR(jumps[0].distance, 2.0f, 1e-5f);
  // Smooth motion, standing still, or a sprint are not jumps.
  EXPECT_TRUE(find_position_jumps(moving_poses(100, 0.02f, 0, 0.0f), 1.0 / 60.0).empty());
  EXPECT_TRUE(find_position_jumps(moving_poses(100, 0.0f, 0, 0.0f), 1.0 / 60.0).empty());
  EXPECT_TRUE(find_position_jumps(moving_poses(100, 0.15f, 0, 0.0f), 1.0 / 60.0).empty());  // 9 m/s
  // A 0.5 m jump inside a standing clip (30 m/s) is one.
  const auto standing = find_position_jumps(moving_poses(50, 0.0f, 20, 0.5f), 1.0 / 60.0);
  ASSERT_EQ(standing.size(), 1u);
  EXPECT_EQ(standing[0].frame, 20u);
  // Another segment, an absent segment, too few poses.
  JumpOptions other;
  other.segment = 1;
  EXPECT_TRUE(find_position_jumps(jumpy, 1.0 / 60.0, other).empty());
  other.segment = 7;
  EXPECT_TRUE(find_position_jumps(jumpy, 1.0 / 60.0, other).empty());
  EXPECT_TRUE(find_position_jumps(std::span(jumpy).first(1), 1.0 / 60.0).empty());
}

}  // namespace
}  // namespace interpose::bvh
