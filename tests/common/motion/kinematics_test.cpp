// Forward kinematics (local <-> absolute) and LimbLengthJob.

#include "interpose/motion/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "interpose/motion/tracker_figure.h"
#include "interpose_test_helpers.h"
#include "motion_test_data.h"

namespace interpose::motion {
namespace {

using interpose::testing::PoseNear;
using interpose::testing::QuatNear;
using interpose::testing::VecNear;

// A random local pose: random rotations, translations near each link's rest.
LocalPose random_local_pose(std::mt19937& rng, const Skeleton& skeleton) {
  LocalPose local = rest_local_pose(skeleton);
  local.translations[0] = test_data::random_position(rng);
  for (std::size_t i = 0; i < skeleton.segment_count(); ++i) {
    local.rotations[i] = test_data::random_unit_quat(rng);
    if (i > 0) local.translations[i] += test_data::random_position(rng, 0.1f);
  }
  return local;
}

void expect_round_trips(const Skeleton& skeleton, std::uint32_t seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 50; ++trial) {
    // absolute -> local -> absolute
    const Pose absolute = test_data::random_pose(rng, skeleton.segment_count());
    LocalPose local;
    to_local(skeleton, absolute, local);
    ASSERT_EQ(local.rotations.size(), skeleton.segment_count());
    Pose back(skeleton.segment_count());
    to_absolute(skeleton, local, back.view());
    ASSERT_TRUE(PoseNear(back, absolute, 2e-5f, 2e-5f)) << "trial " << trial;

    // local -> absolute -> local
    const LocalPose original = random_local_pose(rng, skeleton);
    Pose pose(skeleton.segment_count());
    to_absolute(skeleton, original, pose.view());
    LocalPose again;
    to_local(skeleton, pose, again);
    for (std::size_t i = 0; i < skeleton.segment_count(); ++i) {
      ASSERT_TRUE(QuatNear(again.rotations[i], original.rotations[i], 5e-5f)) << "segment " << i;
      ASSERT_TRUE(VecNear(again.translations[i], original.translations[i], 2e-5f)) << "segment " << i;
    }
  }
}

TEST(ForwardKinematics, RoundTripsOnTheTrackerFigure) { expect_round_trips(tracker_figure(), 11); }

TEST(ForwardKinematics, RoundTripsOnARandom31SegmentTree) {
  std::mt19937 rng(12);
  for (int s = 0; s < 5; ++s) expect_round_trips(test_data::random_skeleton(rng, 31), 100 + s);
}

TEST(ForwardKinematics, RestPosePlacesSegmentsAtTheirRestOffsets) {
  const Skeleton& figure = tracker_figure();
  Pose pose(figure.segment_count());
  to_absolute(figure, rest_local_pose(figure), pose.view());
  EXPECT_TRUE(VecNear(pose.position(tracker::kHips), Vec3(0.0f), 0.0f));
  EXPECT_TRUE(VecNear(pose.position(tracker::kChest), Vec3(0.0f, tracker::kTorsoLength, 0.0f), 1e-6f));
  EXPECT_TRUE(VecNear(pose.position(tracker::kLeftLowerArm),
                      Vec3(tracker::kShoulderHalfWidth, tracker::kTorsoLength + tracker::kShoulderHeight - tracker::kUpperArmLength, 0.0f),
                      1e-6f));
  EXPECT_TRUE(VecNear(pose.position(tracker::kRightLowerLeg), Vec3(-tracker::kHipHalfWidth, -tracker::kThighLength, 0.0f), 1e-6f));
  // A rotated parent carries its children: rotate the hips 90 degrees about y.
  LocalPose local = rest_local_pose(figure);
  local.rotations[tracker::kHips] = glm::angleAxis(test_data::kPi / 2, Vec3(0, 1, 0));
  to_absolute(figure, local, pose.view());
  // x to the figure's left maps to -z after +90 degrees about y.
  EXPECT_TRUE(VecNear(pose.position(tracker::kLeftLowerLeg), Vec3(0.0f, -tracker::kThighLength, -tracker::kHipHalfWidth), 1e-6f));
}

// Checks every link of `pose` against the skeleton: rigid offset == attach,
// line length == length, each to 1e-5 relative (absolute for zero offsets).
void expect_limbs_at_rest_length(const Skeleton& skeleton, PoseConstView pose) {
  for (std::size_t i = 1; i < skeleton.segment_count(); ++i) {
    const SegmentDef& s = skeleton.segment(i);
    const auto parent = static_cast<std::size_t>(s.parent);
    const Vec3 local = glm::conjugate(pose.orientation(parent)) * (pose.position(i) - pose.position(parent));
    if (s.link == LinkKind::kRigid) {
      const float scale = std::max(glm::length(s.attach), 1.0f);
      EXPECT_LE(glm::length(local - s.attach), 1e-5f * scale) << "rigid segment " << i;
    } else {
      const float length = glm::length(local - s.attach);
      EXPECT_LE(std::fabs(length - s.length), 1e-5f * s.length) << "line segment " << i;
    }
  }
}

void expect_limb_length_job(const Skeleton& skeleton, std::uint32_t seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 50; ++trial) {
    // Poses whose limbs are anything but rest length (tracker noise).
    const Pose original = test_data::random_pose(rng, skeleton.segment_count());
    Pose pose = original;
    const LimbLengthJob job{&skeleton, pose.view()};
    ASSERT_TRUE(job.Validate());
    ASSERT_TRUE(job.Run());
    expect_limbs_at_rest_length(skeleton, pose);
    EXPECT_EQ(pose.position(0), original.position(0)) << "root position kept";
    for (std::size_t i = 0; i < skeleton.segment_count(); ++i) {
      const Quat a = pose.orientation(i), b = original.orientation(i);
      EXPECT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w) << "orientation " << i << " kept";
      // Lines keep their direction from the attach point.
      const SegmentDef& s = skeleton.segment(i);
      if (i > 0 && s.link == LinkKind::kLine) {
        const auto parent = static_cast<std::size_t>(s.parent);
        const Quat inv_now = glm::conjugate(pose.orientation(parent));
        const Vec3 now = inv_now * (pose.position(i) - pose.position(parent)) - s.attach;
        // The original direction, measured against the *original* parent position.
        const Vec3 before = glm::conjugate(original.orientation(parent)) *
                                (original.position(i) - original.position(parent)) - s.attach;
        EXPECT_TRUE(VecNear(glm::normalize(now), glm::normalize(before), 1e-4f)) << "line " << i << " direction";
      }
    }
    // Running again changes nothing beyond rounding (idempotent).
    Pose twice = pose;
    ASSERT_TRUE((LimbLengthJob{&skeleton, twice.view()}.Run()));
    EXPECT_TRUE(PoseNear(twice, pose, 1e-5f, 1e-6f));
  }
}

TEST(LimbLengthJob, LeavesEveryLimbAtRestLengthOnTheTrackerFigure) { expect_limb_length_job(tracker_figure(), 21); }

TEST(LimbLengthJob, LeavesEveryLimbAtRestLengthOnRandomTrees) {
  std::mt19937 rng(22);
  for (int s = 0; s < 5; ++s) expect_limb_length_job(test_data::random_skeleton(rng, 31), 200 + s);
}

TEST(LimbLengthJob, DegenerateLineUsesTheRestDirection) {
  const Skeleton& figure = tracker_figure();
  Pose pose(figure.segment_count());  // every segment at the origin, identity
  // Put the left lower arm exactly on its shoulder point: no direction.
  pose.set_position(tracker::kLeftLowerArm, figure.segment(tracker::kLeftLowerArm).attach);
  ASSERT_TRUE((LimbLengthJob{&figure, pose.view()}.Run()));
  expect_limbs_at_rest_length(figure, pose);
  // Chest collapsed on the hips -> rest direction up.
  EXPECT_TRUE(VecNear(pose.position(tracker::kChest), Vec3(0.0f, tracker::kTorsoLength, 0.0f), 1e-6f));
  EXPECT_TRUE(VecNear(pose.position(tracker::kLeftLowerArm), pose.position(tracker::kChest) +
                                                                 figure.rest_translation(tracker::kLeftLowerArm),
                      1e-6f));
}

TEST(LimbLengthJob, RejectsInvalidInput) {
  const Skeleton& figure = tracker_figure();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Pose good(figure.segment_count());
  EXPECT_TRUE((LimbLengthJob{&figure, good.view()}.Validate()));

  const JobStatus null_skeleton = LimbLengthJob{nullptr, good.view()}.Run();
  EXPECT_FALSE(null_skeleton);
  EXPECT_NE(std::string(null_skeleton.error).find("skeleton is null"), std::string::npos);

  EXPECT_FALSE((LimbLengthJob{&figure, PoseView{nullptr, figure.segment_count()}}.Run()));

  Pose small(figure.segment_count() - 1);
  const JobStatus wrong_size = LimbLengthJob{&figure, small.view()}.Run();
  EXPECT_FALSE(wrong_size);
  EXPECT_NE(std::string(wrong_size.error).find("segment count"), std::string::npos);
  Pose large(figure.segment_count() + 1);
  EXPECT_FALSE((LimbLengthJob{&figure, large.view()}.Run()));

  for (std::size_t i = 0; i < figure.segment_count(); ++i) {
    Pose bad = good;
    bad.set_orientation(i, Quat(1.1f, 0.0f, 0.0f, 0.0f));
    const JobStatus non_unit = LimbLengthJob{&figure, bad.view()}.Run();
    EXPECT_FALSE(non_unit) << "segment " << i;
    if (!non_unit) {
      EXPECT_NE(std::string(non_unit.error).find("non-unit"), std::string::npos);
    }
    // Rejected before anything is written.
    EXPECT_TRUE(PoseNear(bad, good, 0.0f, 1.0f));

    bad = good;
    bad.set_orientation(i, Quat(nan, 0.0f, 0.0f, 0.0f));
    EXPECT_FALSE((LimbLengthJob{&figure, bad.view()}.Run())) << "NaN orientation, segment " << i;

    bad = good;
    bad.set_position(i, Vec3(0.0f, nan, 0.0f));
    EXPECT_FALSE((LimbLengthJob{&figure, bad.view()}.Run())) << "NaN position, segment " << i;
  }
}

}  // namespace
}  // namespace interpose::motion
