// interpose::wire: framing, message sizes, database conversion, digests.
#include <gtest/gtest.h>

#include <cstring>

#include "demo_database.h"
#include "interpose/wire/database_codec.h"
#include "interpose/wire/digest.h"
#include "interpose/wire/framing.h"
#include "interpose/wire/quantize.h"

namespace interpose::testing {
namespace {

pb::Envelope relayed_reach(std::uint32_t avatar, std::uint64_t start_ms) {
  pb::Envelope e;
  std::string error;
  *e.mutable_update()->mutable_reach_pose() = *wire::make_reach_pose({-0.35f, 1.25f, 0.45f}, &error);
  e.mutable_update()->set_avatar(avatar);
  e.mutable_update()->set_start_ms(start_ms);
  return e;
}

TEST(Framing, RoundTripsThroughByteByByteFeeding) {
  std::string stream;
  for (int i = 0; i < 5; ++i) wire::append_frame(relayed_reach(static_cast<std::uint32_t>(i), 1000u * static_cast<std::uint32_t>(i)), &stream);
  wire::FrameDecoder decoder(1024);
  int decoded = 0;
  pb::Envelope out;
  for (const char c : stream) {
    decoder.feed(std::string_view(&c, 1));
    while (decoder.next(&out) == wire::FrameDecoder::Result::kMessage) {
      EXPECT_EQ(out.update().avatar(), static_cast<std::uint32_t>(decoded));
      EXPECT_EQ(out.update().reach_pose().y_mm(), 1250);
      ++decoded;
    }
  }
  EXPECT_EQ(decoded, 5);
  EXPECT_EQ(decoder.buffered(), 0u);
}

TEST(Framing, OversizedPrefixFailsWithoutBufferingTheBody) {
  wire::FrameDecoder decoder(100);
  decoder.feed(std::string("\xe9\x07", 2));  // 1001
  pb::Envelope out;
  ASSERT_EQ(decoder.next(&out), wire::FrameDecoder::Result::kError);
  EXPECT_EQ(decoder.error_code(), pb::ERROR_FRAME_TOO_LARGE);
  EXPECT_NE(decoder.error().find("1001"), std::string::npos) << decoder.error();
  EXPECT_EQ(decoder.buffered(), 0u);
  // Sticky.
  decoder.feed("abc");
  EXPECT_EQ(decoder.next(&out), wire::FrameDecoder::Result::kError);
}

TEST(Framing, IncompletePrefixAndBodyWaitForMore) {
  wire::FrameDecoder decoder(1 << 20);
  pb::Envelope out;
  decoder.feed(std::string("\x80", 1));
  EXPECT_EQ(decoder.next(&out), wire::FrameDecoder::Result::kNeedMore);
  decoder.feed(std::string("\x01", 1));  // 128
  EXPECT_EQ(decoder.next(&out), wire::FrameDecoder::Result::kNeedMore);
  EXPECT_EQ(decoder.pending_frame_bytes(), 128u);
}

TEST(Framing, TypicalParameterMessagesFit24BytesOnTheWire) {
  // Relayed form (with a server-assigned avatar id up to 16383 and a start time
  // an hour into the server's life), framing and envelope included.
  const std::size_t reach = wire::encode_frame(relayed_reach(16383, 3'600'000)).size();
  EXPECT_LE(reach, 24u);
  pb::Envelope generic;
  std::string error;
  const float values[3] = {-0.35f, 1.25f, 0.45f};
  *generic.mutable_update()->mutable_generic() = *wire::make_generic(2, values, &error);
  generic.mutable_update()->set_avatar(16383);
  generic.mutable_update()->set_start_ms(3'600'000);
  EXPECT_LE(wire::encode_frame(generic).size(), 24u);
  pb::Envelope walk;
  walk.mutable_update()->mutable_walk()->set_slope_cdeg(-1250);
  walk.mutable_update()->mutable_anchor()->set_heading_cdeg(17999);
  walk.mutable_update()->set_avatar(16383);
  walk.mutable_update()->set_start_ms(3'600'000);
  EXPECT_LE(wire::encode_frame(walk).size(), 24u);
  // What a client sends (no avatar, start "now") is smaller still.
  EXPECT_LE(wire::encode_frame(relayed_reach(0, 0)).size(), 16u);
}

TEST(Quantize, RoundsToMillimetresAndBack) {
  std::string error;
  auto pose = wire::make_reach_pose({0.0004f, -0.0006f, 1.2345f}, &error);
  ASSERT_TRUE(pose) << error;
  EXPECT_EQ(pose->x_mm(), 0);
  EXPECT_EQ(pose->y_mm(), -1);
  EXPECT_EQ(pose->z_mm(), 1235);
  EXPECT_EQ(wire::reach_target(*pose).z, 1.235f);
}

TEST(Digest, Sha256MatchesTheKnownVector) {
  EXPECT_EQ(wire::to_hex(wire::sha256_bytes("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Digest, PoseDigestSeesOneUlp) {
  std::vector<float> pose(56, 0.5f);
  const std::uint64_t a = wire::pose_digest(pose);
  pose[17] = std::nextafter(pose[17], 1.0f);
  EXPECT_NE(a, wire::pose_digest(pose));
}

TEST(DatabaseCodec, RoundTripIsBitExact) {
  const motion::Database db = test::make_demo_database(3, 8);
  const std::string bytes = wire::serialize_database(db, {"n", "d", "s"});
  EXPECT_EQ(bytes, wire::serialize_database(db, {"n", "d", "s"}));  // deterministic
  std::string error;
  wire::DatabaseMetadata metadata;
  auto back = wire::parse_database(bytes, &error, &metadata);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(metadata.name, "n");
  EXPECT_EQ(metadata.source, "s");
  EXPECT_TRUE(back->skeleton() == db.skeleton());
  ASSERT_EQ(back->grids().size(), db.grids().size());
  for (std::size_t g = 0; g < db.grids().size(); ++g) {
    const motion::MotionGrid& a = db.grids()[g];
    const motion::MotionGrid& b = back->grids()[g];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.parameter_names, b.parameter_names);
    EXPECT_EQ(a.parameter_site, b.parameter_site);
    EXPECT_TRUE(a.grid == b.grid);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.sample_count, b.sample_count);
    EXPECT_EQ(a.durations, b.durations);
    ASSERT_EQ(a.poses.size(), b.poses.size());
    EXPECT_EQ(std::memcmp(a.poses.data(), b.poses.data(), a.poses.size() * sizeof(float)), 0);
  }
  EXPECT_EQ(wire::serialize_database(*back, {"n", "d", "s"}), bytes);
}

TEST(DatabaseCodec, CycleRotationsSurviveTheRoundTrip) {
  const motion::Database demo = test::make_demo_database(2, 4);
  std::vector<motion::MotionGrid> grids(demo.grids().begin(), demo.grids().end());
  motion::MotionGrid& wave = grids[1];
  for (std::uint32_t n = 0; n < wave.grid.node_count(); ++n)
    wave.cycle_rotations.push_back(glm::angleAxis(0.1f * static_cast<float>(n + 1), motion::Vec3(0.0f, 1.0f, 0.0f)));
  std::string error;
  auto db = motion::Database::Create(demo.skeleton(), grids, &error);
  ASSERT_TRUE(db) << error;
  auto back = wire::parse_database(wire::serialize_database(*db), &error);
  ASSERT_TRUE(back) << error;
  ASSERT_EQ(back->grids()[1].cycle_rotations.size(), wave.cycle_rotations.size());
  for (std::size_t n = 0; n < wave.cycle_rotations.size(); ++n) {
    const motion::Quat& a = wave.cycle_rotations[n];
    const motion::Quat& b = back->grids()[1].cycle_rotations[n];
    EXPECT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w) << "node " << n;
  }
}

TEST(DatabaseCodec, InvalidDatabaseIsRejectedNamingTheProblem) {
  const motion::Database db = test::make_demo_database(2, 4);
  pb::Database message = wire::to_proto(db);
  std::string error;
  // A non-unit orientation in node 1 of grid 0.
  const std::size_t floats = db.floats_per_pose();
  message.mutable_grids(0)->set_poses(static_cast<int>(floats + motion::float_index(3, motion::kQw)), 7.0f);
  EXPECT_FALSE(wire::from_proto(message, &error));
  EXPECT_NE(error.find("node 1"), std::string::npos) << error;
  EXPECT_NE(error.find("segment 3"), std::string::npos) << error;

  message = wire::to_proto(db);
  message.set_format_version(99);
  EXPECT_FALSE(wire::from_proto(message, &error));
  EXPECT_NE(error.find("format version 99"), std::string::npos) << error;

  message = wire::to_proto(db);
  message.mutable_grids(1)->mutable_axes(0)->set_spacing(-1.0f);
  EXPECT_FALSE(wire::from_proto(message, &error));
  EXPECT_NE(error.find("'wave'"), std::string::npos) << error;

  EXPECT_FALSE(wire::parse_database("not a database", &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace interpose::testing
