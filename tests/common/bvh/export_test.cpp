// BVH export: Euler decomposition, import -> export -> import round trips,
// and the export's error cases.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "interpose/bvh/convert.h"
#include "interpose/bvh/export.h"
#include "interpose/motion/kinematics.h"
#include "interpose_test_helpers.h"

namespace interpose::bvh {
namespace {

using interpose::testing::QuatNear;
using interpose::testing::VecNear;
using motion::Quat;
using motion::Vec3;

Quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return glm::normalize(Quat(n(rng), n(rng), n(rng), n(rng)));
}

TEST(BvhExport, EulerAnglesRecomposeTheRotation) {
  std::mt19937 rng(7);
  for (EulerOrder order : {EulerOrder::kZXY, EulerOrder::kZYX}) {
    for (int k = 0; k < 200; ++k) {
      const Quat q = random_rotation(rng);
      const glm::dvec3 a = euler_angles(q, order);
      const glm::dvec3 second = order == EulerOrder::kZXY ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
      const glm::dvec3 third = order == EulerOrder::kZXY ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
      const glm::dquat r = glm::angleAxis(a[0], glm::dvec3(0, 0, 1)) * glm::angleAxis(a[1], second) * glm::angleAxis(a[2], third);
      EXPECT_TRUE(QuatNear(Quat(r), q, 2e-6f)) << "order " << static_cast<int>(order) << " sample " << k;
    }
  }
  // Known value: Rz(30) Rx(-40) Ry(75).
  const Quat q = glm::angleAxis(glm::radians(30.0f), Vec3(0, 0, 1)) * glm::angleAxis(glm::radians(-40.0f), Vec3(1, 0, 0)) *
                 glm::angleAxis(glm::radians(75.0f), Vec3(0, 1, 0));
  const glm::dvec3 a = glm::degrees(euler_angles(q, EulerOrder::kZXY));
  EXPECT_NEAR(a[0], 30.0, 1e-4);
  EXPECT_NEAR(a[1], -40.0, 1e-4);
  EXPECT_NEAR(a[2], 75.0, 1e-4);
}

// A skeleton whose index order is not depth-first, with a line link (so its
// joint needs position channels), and sites, one with a space in its name.
motion::Skeleton test_skeleton() {
  std::vector<motion::SegmentDef> segments(5);
  segments[0] = {"pelvis", -1, motion::LinkKind::kRigid, Vec3(0), 0, Vec3(0, -1, 0)};
  segments[1] = {"left thigh", 0, motion::LinkKind::kRigid, Vec3(0.1f, -0.05f, 0), 0, Vec3(0, -1, 0)};
  segments[2] = {"torso", 0, motion::LinkKind::kLine, Vec3(0, 0.1f, 0), 0.4f, Vec3(0, 1, 0)};
  segments[3] = {"left_shin", 1, motion::LinkKind::kRigid, Vec3(0, -0.42f, 0), 0, Vec3(0, -1, 0)};
  segments[4] = {"head", 2, motion::LinkKind::kRigid, Vec3(0, 0.25f, 0.02f), 0, Vec3(0, -1, 0)};
  std::vector<motion::SiteDef> sites{{"left foot", 3, Vec3(0, -0.43f, 0.05f)}, {"crown", 4, Vec3(0, 0.2f, 0)}};
  std::string error;
  auto s = motion::Skeleton::Create(segments, sites, &error);
  EXPECT_TRUE(s) << error;
  return *s;
}

std::vector<motion::Pose> random_poses(const motion::Skeleton& s, std::size_t frames, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<motion::Pose> poses;
  for (std::size_t f = 0; f < frames; ++f) {
    motion::LocalPose local = motion::rest_local_pose(s);
    for (std::size_t i = 0; i < s.segment_count(); ++i) local.rotations[i] = random_rotation(rng);
    local.translations[0] = Vec3(u(rng), 0.9f + 0.1f * u(rng), u(rng));
    // The line link varies its direction (length stays 0.4 from the attach).
    local.translations[2] = s.segment(2).attach + 0.4f * glm::normalize(Vec3(0.3f * u(rng), 1.0f, 0.3f * u(rng)));
    motion::Pose p(s.segment_count());
    motion::to_absolute(s, local, p.view());
    poses.push_back(std::move(p));
  }
  return poses;
}

Clip reimport(const std::string& text, ConvertOptions options = {}) {
  ParseError parse_error;
  const auto raw = parse(text, "export.bvh", &parse_error);
  EXPECT_TRUE(raw) << parse_error.to_string() << "\n" << text.substr(0, 2000);
  if (!raw) throw std::runtime_error(parse_error.to_string());
  std::string error;
  auto clip = convert(*raw, options, &error);
  EXPECT_TRUE(clip) << error;
  if (!clip) throw std::runtime_error(error);
  return std::move(*clip);
}

std::string export_text(const motion::Skeleton& s, std::span<const motion::Pose> poses, double dt,
                        const ExportOptions& options = {}) {
  std::ostringstream out;
  std::string error;
  EXPECT_TRUE(write_bvh(out, s, poses, dt, options, &error)) << error;
  return out.str();
}

// World positions of every segment (by sanitized name) and site agree.
void expect_same_motion(const motion::Skeleton& s, std::span<const motion::Pose> poses, const Clip& back,
                        float max_distance, float max_angle) {
  ASSERT_EQ(back.poses.size(), poses.size());
  ASSERT_EQ(back.skeleton.segment_count(), s.segment_count());
  for (std::size_t i = 0; i < s.segment_count(); ++i) {
    std::string name = s.segment(i).name;
    for (char& c : name) c = c == ' ' ? '_' : c;
    const auto j = back.skeleton.find_segment(name);
    ASSERT_TRUE(j) << name;
    for (std::size_t f = 0; f < poses.size(); ++f) {
      EXPECT_TRUE(VecNear(back.poses[f].position(*j), poses[f].position(i), max_distance)) << name << " frame " << f;
      EXPECT_TRUE(QuatNear(back.poses[f].orientation(*j), poses[f].orientation(i), max_angle)) << name << " frame " << f;
    }
  }
  ASSERT_EQ(back.skeleton.sites().size(), s.sites().size());
  for (std::size_t k = 0; k < s.sites().size(); ++k) {
    const auto& site = s.sites()[k];
    const auto j = static_cast<std::size_t>(back.skeleton.sites()[k].segment);
    for (std::size_t f = 0; f < poses.size(); ++f)
      EXPECT_TRUE(VecNear(motion::transform_point(back.poses[f], j, back.skeleton.sites()[k].offset),
                          motion::transform_point(poses[f], static_cast<std::size_t>(site.segment), site.offset), max_distance));
  }
}

TEST(BvhExport, SyntheticRoundTripBothOrders) {
  const motion::Skeleton s = test_skeleton();
  std::mt19937 rng(11);
  const std::vector<motion::Pose> poses = random_poses(s, 40, rng);
  for (EulerOrder order : {EulerOrder::kZXY, EulerOrder::kZYX}) {
    ExportOptions options;
    options.order = order;
    const std::string text = export_text(s, poses, 1.0 / 120.0, options);
    EXPECT_NE(text.find(order == EulerOrder::kZXY ? "Zrotation Xrotation Yrotation" : "Zrotation Yrotation Xrotation"),
              std::string::npos);
    // The line-link torso gets position channels; the rigid thigh does not.
    EXPECT_NE(text.find("JOINT torso\n\t{\n\t\tOFFSET"), std::string::npos) << text.substr(0, 600);
    EXPECT_NE(text.find("JOINT left_thigh\n\t{\n\t\tOFFSET 0.1 -0.05 0\n\t\tCHANNELS 3 "), std::string::npos) << text.substr(0, 600);
    const Clip back = reimport(text);
    EXPECT_EQ(back.unit, LengthUnit::kMetre);
    EXPECT_EQ(back.translation, TranslationRule::kChannelsReplaceOffset);  // the torso's channels
    EXPECT_NEAR(back.frame_time, 1.0 / 120.0, 1e-15);
    expect_same_motion(s, poses, back, 2e-6f, 2e-5f);
    // Depth-first order on re-import: pelvis, left_thigh, left_shin, torso, head.
    EXPECT_EQ(back.skeleton.segment(2).name, "left_shin");
    EXPECT_EQ(back.skeleton.sites()[0].name, "left_shin_end");
  }
}

TEST(BvhExport, CentimetreOutputRoundTrips) {
  const motion::Skeleton s = test_skeleton();
  std::mt19937 rng(3);
  const std::vector<motion::Pose> poses = random_poses(s, 10, rng);
  ExportOptions options;
  options.units_per_metre = 100.0f;
  ConvertOptions in;
  in.units_to_metres = 0.01f;
  const Clip back = reimport(export_text(s, poses, 0.04, options), in);
  EXPECT_EQ(back.unit, LengthUnit::kCentimetre);
  expect_same_motion(s, poses, back, 5e-6f, 2e-5f);
}

TEST(BvhExport, ImportExportImportIsStable) {
  // Bandai-style input (channels replace OFFSET) survives two trips.
  const std::string text =
      "HIERARCHY\nROOT Root\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "JOINT Hips\n{\nOFFSET 0 90 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "JOINT Leg\n{\nOFFSET 10 -45 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "End Site\n{\nOFFSET 0 -45 0\n}\n}\n}\n}\n"
      "MOTION\nFrames: 3\nFrame Time: 0.0333333\n"
      "0 0 0 0 0 0  5 91 300 10 20 30  10 -45 0 -5 40 7\n"
      "0 0 0 0 0 0  6 92 310 12 22 -30  10 -45 0 -15 80 9\n"
      "0 0 0 0 0 0  7 91 320 14 -89 31  10 -45 0 -25 120 11\n";
  ConvertOptions centimetres;
  centimetres.units_to_metres = 0.01f;  // a 1 m figure: the size heuristic would say inches
  const Clip first = reimport(text, centimetres);
  EXPECT_EQ(first.translation, TranslationRule::kChannelsReplaceOffset);
  const Clip second = reimport(export_text(first.skeleton, first.poses, first.frame_time));
  expect_same_motion(first.skeleton, first.poses, second, 2e-6f, 2e-5f);
  const Clip third = reimport(export_text(second.skeleton, second.poses, second.frame_time));
  expect_same_motion(first.skeleton, first.poses, third, 2e-6f, 2e-5f);
}

TEST(BvhExport, SaveWritesAFile) {
  const motion::Skeleton s = test_skeleton();
  std::mt19937 rng(5);
  const auto poses = random_poses(s, 3, rng);
  const auto path = std::filesystem::temp_directory_path() / "interpose_bvh_export_test.bvh";
  std::string error;
  ASSERT_TRUE(save_bvh(path, s, poses, 0.01, {}, &error)) << error;
  ParseError parse_error;
  const auto raw = load(path, &parse_error);
  ASSERT_TRUE(raw) << parse_error.to_string();
  EXPECT_EQ(raw->frame_count, 3u);
  EXPECT_EQ(raw->joints.size(), 5u);
  std::filesystem::remove(path);
  EXPECT_FALSE(save_bvh("/nonexistent-dir/x.bvh", s, poses, 0.01, {}, &error));
  EXPECT_NE(error.find("cannot create"), std::string::npos);
}

TEST(BvhExport, ZeroFramesIsValid) {
  const motion::Skeleton s = test_skeleton();
  const std::string text = export_text(s, {}, 0.01);
  EXPECT_NE(text.find("Frames: 0\n"), std::string::npos);
  ConvertOptions in;
  in.units_to_metres = 1.0f;
  EXPECT_EQ(reimport(text, in).poses.size(), 0u);
}

TEST(BvhExport, RejectsBadInput) {
  const motion::Skeleton s = test_skeleton();
  std::mt19937 rng(5);
  auto poses = random_poses(s, 3, rng);
  std::ostringstream out;
  std::string error;
  EXPECT_FALSE(write_bvh(out, s, poses, 0.0, {}, &error));
  EXPECT_NE(error.find("frame_time must be finite and > 0"), std::string::npos) << error;
  ExportOptions bad_units;
  bad_units.units_per_metre = 0.0f;
  EXPECT_FALSE(write_bvh(out, s, poses, 0.01, bad_units, &error));
  EXPECT_NE(error.find("units_per_metre"), std::string::npos) << error;
  std::vector<motion::Pose> wrong;
  wrong.emplace_back(3);
  EXPECT_FALSE(write_bvh(out, s, wrong, 0.01, {}, &error));
  EXPECT_NE(error.find("pose 0 has 3 segments, the skeleton has 5"), std::string::npos) << error;
  poses[2].set_orientation(3, Quat(2, 0, 0, 0));
  EXPECT_FALSE(write_bvh(out, s, poses, 0.01, {}, &error));
  EXPECT_NE(error.find("pose 2, segment 'left_shin'"), std::string::npos) << error;
  // Names that collide once whitespace becomes '_'.
  std::vector<motion::SegmentDef> segments(2);
  segments[0] = {"a b", -1, motion::LinkKind::kRigid, Vec3(0), 0, Vec3(0, -1, 0)};
  segments[1] = {"a_b", 0, motion::LinkKind::kRigid, Vec3(0, 1, 0), 0, Vec3(0, -1, 0)};
  const auto clash = motion::Skeleton::Create(segments, {}, &error);
  ASSERT_TRUE(clash) << error;
  EXPECT_FALSE(write_bvh(out, *clash, {}, 0.01, {}, &error));
  EXPECT_NE(error.find("collides"), std::string::npos) << error;
}

}  // namespace
}  // namespace interpose::bvh
