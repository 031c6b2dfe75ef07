#include "interpose/motions/clip.h"

#include <gtest/gtest.h>

#include <cstring>

#include "interpose_test_helpers.h"

namespace {

using namespace interpose;
using interpose::testing::PoseNear;

// A 3-segment clip whose segments rotate about y at a constant rate and move along x.
motions::Clip turning_clip(std::size_t frames, double rate) {
  motions::Clip clip;
  clip.name = "turning";
  clip.segment_count = 3;
  clip.frame_rate_hz = rate;
  for (std::size_t f = 0; f < frames; ++f) {
    const motion::PoseView pose = clip.append_frame();
    const float t = static_cast<float>(f / rate);
    for (std::size_t s = 0; s < 3; ++s) {
      pose.set_position(s, motion::Vec3(0.5f * t + s, 0.1f * s, 0.0f));
      pose.set_orientation(s, glm::angleAxis(0.8f * t * (s + 1), motion::Vec3(0, 1, 0)));
    }
  }
  return clip;
}

TEST(ResampleUniform, KeepsFirstAndLastSamplesExactlyAndTheDuration) {
  const motions::Clip clip = turning_clip(37, 30.0);
  std::string error;
  for (std::uint32_t count : {2u, 10u, 37u, 80u}) {
    const auto r = motions::resample_uniform(clip, count, &error);
    ASSERT_TRUE(r) << error;
    EXPECT_EQ(r->sample_count, count);
    EXPECT_EQ(r->duration, static_cast<float>(clip.duration()));
    const std::size_t floats = clip.floats_per_pose();
    EXPECT_EQ(std::memcmp(r->poses.data(), clip.frame(0).data, floats * sizeof(float)), 0) << count;
    EXPECT_EQ(std::memcmp(r->poses.data() + (count - 1) * floats, clip.frame(36).data, floats * sizeof(float)), 0)
        << count;
  }
}

TEST(ResampleUniform, UniformTimeScalingSamplesTheMotionAtEvenlySpacedInstants) {
  const motions::Clip clip = turning_clip(31, 30.0);  // 1 s
  std::string error;
  const auto r = motions::resample_uniform(clip, 5, &error);
  ASSERT_TRUE(r) << error;
  // Sample 1 is at 0.25 s: between frames 7 and 8, where the analytic motion is known.
  const motion::PoseConstView s1{r->poses.data() + clip.floats_per_pose(), 3};
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_TRUE(interpose::testing::VecNear(s1.position(s), motion::Vec3(0.125f + s, 0.1f * s, 0.0f), 1e-5f));
    EXPECT_TRUE(interpose::testing::QuatNear(s1.orientation(s), glm::angleAxis(0.2f * (s + 1), motion::Vec3(0, 1, 0)), 1e-5f));
  }
}

TEST(ResampleUniform, RejectsBadInputWithTheClipName) {
  std::string error;
  motions::Clip one = turning_clip(1, 30.0);
  EXPECT_FALSE(motions::resample_uniform(one, 10, &error));
  EXPECT_NE(error.find("turning"), std::string::npos) << error;
  motions::Clip bad_rate = turning_clip(5, 30.0);
  bad_rate.frame_rate_hz = 0.0;
  EXPECT_FALSE(motions::resample_uniform(bad_rate, 10, &error));
  EXPECT_NE(error.find("frame rate"), std::string::npos) << error;
  motions::Clip bad_pose = turning_clip(5, 30.0);
  bad_pose.frame(3).set_orientation(1, motion::Quat(2, 0, 0, 0));
  EXPECT_FALSE(motions::resample_uniform(bad_pose, 10, &error));
  EXPECT_NE(error.find("frame 3 segment 1"), std::string::npos) << error;
  motions::Clip ragged = turning_clip(5, 30.0);
  ragged.poses.pop_back();
  EXPECT_FALSE(motions::resample_uniform(ragged, 10, &error));
  EXPECT_FALSE(motions::resample_uniform(turning_clip(5, 30.0), 1, &error));
}

TEST(ResampleUniform, LongestFrameCountIsTheUniformCount) {
  const std::vector<motions::Clip> clips{turning_clip(12, 30.0), turning_clip(40, 30.0), turning_clip(25, 60.0)};
  EXPECT_EQ(motions::longest_frame_count(clips), 40u);
}

TEST(SampleClip, ClampsOutsideTheClipAndCopiesFramesExactly) {
  const motions::Clip clip = turning_clip(10, 30.0);
  motion::Pose out(3);
  motions::sample_clip(clip, -1.0, out.view());
  EXPECT_EQ(std::memcmp(out.view().data, clip.frame(0).data, clip.floats_per_pose() * sizeof(float)), 0);
  motions::sample_clip(clip, 99.0, out.view());
  EXPECT_EQ(std::memcmp(out.view().data, clip.frame(9).data, clip.floats_per_pose() * sizeof(float)), 0);
  motions::sample_clip(clip, 4.0 / 30.0, out.view());
  EXPECT_TRUE(PoseNear(out, clip.frame(4), 1e-6f, 1e-6f));
}

}  // namespace
