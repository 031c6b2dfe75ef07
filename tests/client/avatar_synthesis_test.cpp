// Client synthesis of every parameter kind on the embedded default database:
// prepare once, evaluate at any time without allocating, bit-identical on a
// database that travelled through the wire codec, anchors place and continue
// motions without a jump.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

#include "allocation_counter.h"
#include "default_database.h"
#include "interpose/client/scenario.h"
#include "interpose/client/synthesis.h"
#include "interpose/wire/database_codec.h"
#include "interpose/wire/framing.h"
#include "interpose/wire/quantize.h"
#include "interpose_test_helpers.h"

namespace interpose::testing {
namespace {

using motion::Vec3;

const motion::Database& db() { return default_database(); }

// What a client holds: the default database after serialize -> parse.
const motion::Database& received_db() {
  static const motion::Database database = [] {
    std::string error;
    auto parsed = wire::parse_database(wire::serialize_database(db()), &error);
    if (!parsed) ADD_FAILURE() << error;
    return std::move(*parsed);
  }();
  return database;
}

const client::Synthesizer& synthesizer() {
  static const client::Synthesizer s(db());
  return s;
}

std::size_t segments() { return db().skeleton().segment_count(); }

bool bit_identical(motion::PoseConstView a, motion::PoseConstView b) {
  return a.segment_count == b.segment_count &&
         std::memcmp(a.data, b.data, motion::pose_float_count(a.segment_count) * sizeof(float)) == 0;
}

// The reach-motion grid's site (the right hand) in a pose.
Vec3 right_hand(motion::PoseConstView pose) {
  static const actions::ReachMotionSpace space = *actions::ReachMotionSpace::Create(db(), "reach_motion", nullptr);
  return space.site_position(pose);
}

constexpr std::uint64_t kStart = 100'000;

pb::ParameterUpdate reach_pose(Vec3 target) {
  pb::ParameterUpdate u;
  std::string error;
  *u.mutable_reach_pose() = *wire::make_reach_pose(target, &error);
  u.set_start_ms(kStart);
  return u;
}

pb::ParameterUpdate reach_motion(Vec3 target) {
  pb::ParameterUpdate u;
  u.mutable_reach_motion()->set_x_mm(static_cast<std::int32_t>(std::lround(target.x * 1000.0f)));
  u.mutable_reach_motion()->set_y_mm(static_cast<std::int32_t>(std::lround(target.y * 1000.0f)));
  u.mutable_reach_motion()->set_z_mm(static_cast<std::int32_t>(std::lround(target.z * 1000.0f)));
  u.set_start_ms(kStart);
  return u;
}

pb::ParameterUpdate walk(double slope_deg, std::uint64_t start = kStart) {
  pb::ParameterUpdate u;
  u.mutable_walk()->set_slope_cdeg(static_cast<std::int32_t>(std::lround(slope_deg * 100.0)));
  u.set_start_ms(start);
  return u;
}

pb::ParameterUpdate write(const std::string& text) {
  pb::ParameterUpdate u;
  u.mutable_write()->set_text(text);
  u.mutable_write()->mutable_board()->set_x_mm(-250);
  u.mutable_write()->mutable_board()->set_y_mm(1350);
  u.mutable_write()->mutable_board()->set_z_mm(420);
  u.mutable_write()->set_letter_height_mm(60);
  u.set_start_ms(kStart);
  return u;
}

pb::ParameterUpdate helix() {
  pb::ParameterUpdate u;
  pb::Helix* h = u.mutable_helix();
  h->set_centre_x_mm(-150), h->set_centre_y_mm(1200), h->set_centre_z_mm(350);
  h->set_radius_mm(100), h->set_rise_mm_per_turn(40), h->set_turns_cturn(200);
  u.set_start_ms(kStart);
  return u;
}

std::vector<pb::ParameterUpdate> one_of_each_kind() {
  std::vector<pb::ParameterUpdate> all = {reach_pose({-0.2f, 1.2f, 0.35f}), reach_motion({-0.25f, 1.15f, 0.4f}),
                                          walk(5.0), write("HI 42"), helix()};
  pb::ParameterUpdate idle;
  idle.mutable_idle();
  idle.set_start_ms(kStart);
  all.push_back(idle);
  for (std::size_t g = 0; g < db().grids().size(); ++g) {  // every grid through the generic message
    const motion::MotionGrid& grid = db().grids()[g];
    std::vector<float> values;
    for (std::size_t d = 0; d < grid.grid.dimensions(); ++d)
      values.push_back(0.4f * grid.grid.axis(d).origin + 0.6f * grid.grid.axis(d).last());
    pb::ParameterUpdate generic;
    std::string error;
    *generic.mutable_generic() = *wire::make_generic(static_cast<std::uint32_t>(g), values, &error);
    generic.set_start_ms(kStart);
    all.push_back(generic);
  }
  return all;
}

TEST(AvatarSynthesis, EveryKindPreparesAndEvaluatesToValidPoses) {
  for (const pb::ParameterUpdate& update : one_of_each_kind()) {
    client::PreparedMotion prepared;
    std::string error;
    ASSERT_TRUE(synthesizer().prepare(update, &prepared, &error)) << update.ShortDebugString() << ": " << error;
    motion::Pose pose(segments());
    for (double t : {-500.0, 0.0, 250.0, 1000.0, 2500.0, 7000.0, 60000.0}) {
      ASSERT_TRUE(synthesizer().evaluate(prepared, static_cast<double>(kStart) + t, pose.view()))
          << update.ShortDebugString() << " t " << t;
      EXPECT_EQ(motion::validate_pose(pose.view()), nullptr) << update.ShortDebugString() << " t " << t;
    }
  }
}

TEST(AvatarSynthesis, IsBitIdenticalOnTheDatabaseAClientReceives) {
  const client::Synthesizer other(received_db());
  for (const pb::ParameterUpdate& update : one_of_each_kind()) {
    motion::Pose a(segments()), b(segments());
    for (double t : {0.0, 333.3, 1234.5, 4321.0}) {
      const double time = static_cast<double>(kStart) + t;
      ASSERT_TRUE(synthesizer().synthesize(update, time, a.view()));
      ASSERT_TRUE(other.synthesize(update, time, b.view()));
      EXPECT_TRUE(bit_identical(a.view(), b.view())) << update.ShortDebugString() << " t " << t;
    }
  }
}

TEST(AvatarSynthesis, EvaluateNeverAllocates) {
  for (const pb::ParameterUpdate& update : one_of_each_kind()) {
    client::PreparedMotion prepared;
    ASSERT_TRUE(synthesizer().prepare(update, &prepared));
    motion::Pose pose(segments());
    bool ok = true;
    const long allocations = allocations_during([&] {
      for (int k = 0; k < 50; ++k)
        ok = synthesizer().evaluate(prepared, static_cast<double>(kStart) + 97.0 * k, pose.view()) && ok;
    });
    EXPECT_TRUE(ok);
    EXPECT_EQ(allocations, 0) << update.ShortDebugString();
  }
}

TEST(AvatarSynthesis, ReachMotionMeetsItsTargetAtTheKeyInstantAndStartsAtRest) {
  const Vec3 target(-0.22f, 1.18f, 0.38f);
  client::PreparedMotion prepared;
  ASSERT_TRUE(synthesizer().prepare(reach_motion(target), &prepared));
  ASSERT_TRUE(prepared.reach_motion.valid());
  motion::Pose key(segments()), before(segments()), rest(segments());
  ASSERT_TRUE(synthesizer().evaluate(prepared, kStart + prepared.reach_motion.key_seconds * 1000.0, key.view()));
  EXPECT_LT(glm::length(right_hand(key.view()) - target), 0.005f);
  // Before the start: the rest pose, the same as the idle kind's.
  ASSERT_TRUE(synthesizer().evaluate(prepared, kStart - 1000.0, before.view()));
  pb::ParameterUpdate idle;
  idle.mutable_idle();
  ASSERT_TRUE(synthesizer().synthesize(idle, 0.0, rest.view()));
  EXPECT_TRUE(PoseNear(before.view(), rest.view(), 0.01f, 0.03f));
}

TEST(AvatarSynthesis, ReachPoseRefinesTheHandOntoTheTarget) {
  const Vec3 target(-0.18f, 1.25f, 0.33f);
  motion::Pose pose(segments());
  ASSERT_TRUE(synthesizer().synthesize(reach_pose(target), 0.0, pose.view()));
  const reach::ReachSpace space = *reach::ReachSpace::Create(db().skeleton(), *db().find_grid("reach"), nullptr);
  EXPECT_LT(glm::length(space.site_position(pose.view()) - target), 0.001f);
  EXPECT_LT(reach::max_relative_limb_length_error(db().skeleton(), pose.view()), 1e-4f);
}

TEST(AvatarSynthesis, AnchorRotatesThenTranslatesEveryPose) {
  for (pb::ParameterUpdate update : {reach_pose({-0.2f, 1.2f, 0.35f}), reach_motion({-0.25f, 1.15f, 0.4f}), helix()}) {
    motion::Pose local(segments()), placed(segments());
    const double t = kStart + 900.0;
    ASSERT_TRUE(synthesizer().synthesize(update, t, local.view()));
    update.mutable_anchor()->set_x_mm(1500), update.mutable_anchor()->set_y_mm(-200);
    update.mutable_anchor()->set_z_mm(-3000), update.mutable_anchor()->set_heading_cdeg(9000);
    ASSERT_TRUE(synthesizer().synthesize(update, t, placed.view()));
    const motion::Quat r = client::heading_rotation(90.0);
    EXPECT_TRUE(QuatNear(r, glm::angleAxis(glm::radians(90.0f), Vec3(0, 1, 0)), 1e-5f));
    for (std::size_t s = 0; s < segments(); ++s) {
      EXPECT_TRUE(VecNear(placed.position(s), r * local.position(s) + Vec3(1.5f, -0.2f, -3.0f), 1e-5f)) << s;
      EXPECT_TRUE(QuatNear(placed.orientation(s), r * local.orientation(s), 1e-5f)) << s;
    }
  }
}

TEST(AvatarSynthesis, WalkProgressesAlongItsHeadingAndClimbsUphill) {
  for (double heading : {0.0, 90.0, -135.0}) {
    pb::ParameterUpdate update = walk(10.0);
    update.mutable_anchor()->set_heading_cdeg(static_cast<std::int32_t>(heading * 100.0));
    motion::Pose a(segments()), b(segments());
    ASSERT_TRUE(synthesizer().synthesize(update, kStart, a.view()));
    ASSERT_TRUE(synthesizer().synthesize(update, kStart + 10'000.0, b.view()));
    const Vec3 travel = b.position(0) - a.position(0);
    const Vec3 forward = client::heading_rotation(heading) * Vec3(0, 0, 1);
    const float along = glm::dot(Vec3(travel.x, 0, travel.z), forward);
    EXPECT_GT(along, 5.0f) << heading;  // about 1 m/s for 10 s
    EXPECT_LT(glm::length(Vec3(travel.x, 0, travel.z) - along * forward), 0.05f * along) << heading;
    EXPECT_NEAR(travel.y / along, std::tan(10.0 * 3.14159265358979 / 180.0), 0.03) << heading;
  }
}

// Largest per-segment position jump between two poses.
float largest_jump(const motion::Pose& a, const motion::Pose& b) {
  float worst = 0.0f;
  for (std::size_t s = 0; s < a.segment_count(); ++s) worst = std::max(worst, glm::length(a.position(s) - b.position(s)));
  return worst;
}

TEST(AvatarSynthesis, ContinuationKeepsTheRootAndThePhaseAcrossSlopeAndHeadingChanges) {
  client::PreparedMotion current;
  ASSERT_TRUE(synthesizer().prepare(walk(0.0), &current));
  std::uint64_t t = kStart;
  double largest_root_jump = 0.0;
  for (int change = 0; change < 6; ++change) {
    t += 1300 + 170 * change;  // mid-stride, not on cycle boundaries
    pb::ParameterUpdate next = walk(change % 2 ? -12.0 : 9.0, t);
    std::optional<double> heading;
    if (change == 3) heading = 30.0;
    std::string error;
    ASSERT_TRUE(synthesizer().continuation_anchor(current, static_cast<double>(t), next, heading, next.mutable_anchor(), &error))
        << error;
    client::PreparedMotion following;
    ASSERT_TRUE(synthesizer().prepare(next, &following));
    motion::Pose before(segments()), after(segments());
    ASSERT_TRUE(synthesizer().evaluate(current, static_cast<double>(t), before.view()));
    ASSERT_TRUE(synthesizer().evaluate(following, static_cast<double>(t), after.view()));
    largest_root_jump = std::max<double>(largest_root_jump, glm::length(before.position(0) - after.position(0)));
    EXPECT_LT(glm::length(before.position(0) - after.position(0)), 0.001f) << "change " << change;  // the wire's mm
    // The limbs move by the slope's (or heading's) difference of the two cycles at one phase, not by a stride.
    EXPECT_LT(largest_jump(before, after), 0.25f) << "change " << change;
    current = following;
  }
  RecordProperty("largest_root_jump_mm", std::to_string(largest_root_jump * 1000.0));
}

TEST(AvatarSynthesis, StandingAfterWalkingStaysWhereTheWalkEnded) {
  client::PreparedMotion walking;
  ASSERT_TRUE(synthesizer().prepare(walk(0.0), &walking));
  const double t = kStart + 4321.0;
  pb::ParameterUpdate reach = reach_motion({-0.25f, 1.15f, 0.4f});
  reach.set_start_ms(static_cast<std::uint64_t>(t));
  ASSERT_TRUE(synthesizer().continuation_anchor(walking, t, reach, std::nullopt, reach.mutable_anchor()));
  motion::Pose before(segments()), after(segments());
  ASSERT_TRUE(synthesizer().evaluate(walking, t, before.view()));
  ASSERT_TRUE(synthesizer().synthesize(reach, t, after.view()));
  EXPECT_GT(before.position(0).z, 3.0f);  // it walked
  EXPECT_LT(glm::length(before.position(0) - after.position(0)), 0.001f);
  // Standing to standing keeps the placement: the feet do not slide.
  pb::ParameterUpdate pose = reach_pose({-0.2f, 1.2f, 0.35f});
  client::PreparedMotion reaching;
  ASSERT_TRUE(synthesizer().prepare(reach, &reaching));
  ASSERT_TRUE(synthesizer().continuation_anchor(reaching, t + 5000.0, pose, std::nullopt, pose.mutable_anchor()));
  EXPECT_EQ(pose.anchor().x_mm(), reach.anchor().x_mm());
  EXPECT_EQ(pose.anchor().z_mm(), reach.anchor().z_mm());
  EXPECT_EQ(pose.anchor().heading_cdeg(), reach.anchor().heading_cdeg());
}

TEST(AvatarSynthesis, HelixAndWritingKeepTheHandOnTheirPath) {
  for (const pb::ParameterUpdate& update : {helix(), write("AB")}) {
    client::PreparedMotion prepared;
    ASSERT_TRUE(synthesizer().prepare(update, &prepared));
    const actions::PathMotionPlan& plan = prepared.path;
    ASSERT_GT(plan.path_seconds, 0.0);
    motion::Pose pose(segments());
    float worst = 0.0f;
    for (int k = 0; k <= 20; ++k) {
      const double s = plan.path_start_seconds + plan.path_seconds * k / 20.0;
      ASSERT_TRUE(synthesizer().evaluate(prepared, kStart + s * 1000.0, pose.view()));
      const Vec3 on_path = update.has_helix() ? prepared.helix.point(k / 20.0)
                                              : writing::sample_path(*prepared.hand_path, s - plan.path_start_seconds).position;
      worst = std::max(worst, glm::length(right_hand(pose.view()) - on_path));
    }
    EXPECT_LT(worst, 0.01f) << update.ShortDebugString();
  }
}

TEST(AvatarSynthesis, BadUpdatesFailToPrepareWithAMessage) {
  client::PreparedMotion prepared;
  std::string error;
  EXPECT_FALSE(synthesizer().prepare(write("héllo"), &prepared, &error));
  EXPECT_NE(error.find("write:"), std::string::npos) << error;
  EXPECT_FALSE(prepared.valid());
  EXPECT_FALSE(synthesizer().prepare(pb::ParameterUpdate{}, &prepared, &error));
  EXPECT_NE(error.find("no parameter kind"), std::string::npos) << error;
  pb::ParameterUpdate flat = helix();
  flat.mutable_helix()->set_radius_mm(0);
  EXPECT_FALSE(synthesizer().prepare(flat, &prepared, &error));
  EXPECT_NE(error.find("radius"), std::string::npos) << error;
  pb::ParameterUpdate generic;
  generic.mutable_generic()->set_grid(99);
  EXPECT_FALSE(synthesizer().prepare(generic, &prepared, &error));
  EXPECT_NE(error.find("grid 99"), std::string::npos) << error;
  motion::Pose pose(segments());
  EXPECT_FALSE(synthesizer().evaluate(prepared, 0.0, pose.view()));  // not prepared
}

TEST(AvatarSynthesis, EveryScenarioKindSynthesizes) {
  client::Scenario scenario("mixed", 7);
  for (int k = 0; k < 24; ++k) {
    pb::ParameterUpdate update = scenario.next(db());
    update.set_start_ms(kStart);
    motion::Pose pose(segments());
    std::string detail;
    EXPECT_TRUE(synthesizer().synthesize(update, kStart + 800.0, pose.view(), &detail))
        << update.ShortDebugString() << ": " << detail;
  }
}

TEST(AvatarSynthesis, ScenarioNamesListExactlyTheValidScenarios) {
  const std::string names = client::Scenario::Names();
  std::vector<std::string> listed;
  for (std::size_t at = 0; at <= names.size();) {
    const std::size_t bar = std::min(names.find(" | ", at), names.size());
    listed.push_back(names.substr(at, bar - at));
    at = bar + 3;
  }
  ASSERT_EQ(listed.size(), 7u) << names;
  EXPECT_EQ(listed.back(), "mixed");
  for (const std::string& name : listed) EXPECT_TRUE(client::Scenario::Valid(name)) << name;
  EXPECT_FALSE(client::Scenario::Valid("mixed | walk"));
  EXPECT_FALSE(client::Scenario::Valid(""));
}

// Wire size of each kind as relayed (server-assigned avatar id up to 16383, a
// start time an hour into the server's life), framing and envelope included.
std::size_t relayed_bytes(pb::ParameterUpdate update) {
  update.set_avatar(16383);
  update.set_start_ms(3'600'000);
  pb::Envelope envelope;
  *envelope.mutable_update() = std::move(update);
  return wire::encode_frame(envelope).size();
}

TEST(WireSize, EveryKindAndAContinuedWalk) {
  // At the origin (no anchor): the typical messages.
  EXPECT_LE(relayed_bytes(reach_pose({-0.2f, 1.2f, 0.35f})), 24u);
  EXPECT_LE(relayed_bytes(reach_motion({-0.25f, 1.15f, 0.4f})), 24u);
  EXPECT_LE(relayed_bytes(walk(-12.5)), 24u);
  pb::ParameterUpdate idle;
  idle.mutable_idle();
  EXPECT_LE(relayed_bytes(idle), 16u);
  // A walk continued 40 m from the origin, turned, mid-stride: the anchor
  // costs 4 varints more.
  pb::ParameterUpdate continued = walk(-12.5);
  *continued.mutable_anchor() = *client::make_anchor({25.0f, 1.2f, -40.0f}, 90.0, 0.6, nullptr);
  const std::size_t walk_bytes = relayed_bytes(continued);
  EXPECT_LE(walk_bytes, 38u);
  // Reach after walking somewhere: same anchor without a phase.
  pb::ParameterUpdate placed = reach_motion({-0.25f, 1.15f, 0.4f});
  *placed.mutable_anchor() = *client::make_anchor({25.0f, 1.2f, -40.0f}, 90.0, 0.0, nullptr);
  EXPECT_LE(relayed_bytes(placed), 40u);
  // Text and helix grow with their content; a five-letter word fits 40.
  EXPECT_LE(relayed_bytes(write("HELLO")), 40u);
  EXPECT_LE(relayed_bytes(helix()), 36u);
  std::cout << "relayed frame bytes: reach_pose " << relayed_bytes(reach_pose({-0.2f, 1.2f, 0.35f})) << ", reach_motion "
            << relayed_bytes(reach_motion({-0.25f, 1.15f, 0.4f})) << ", walk " << relayed_bytes(walk(-12.5))
            << ", continued walk " << walk_bytes << ", placed reach_motion " << relayed_bytes(placed) << ", write HELLO "
            << relayed_bytes(write("HELLO")) << ", helix " << relayed_bytes(helix()) << ", idle " << relayed_bytes(idle)
            << "\n";
}

// One message describes a whole motion; streaming that motion as quantized
// poses at 20 Hz (per pose: 16-bit quaternion components per segment + a
// 32-bit root position, payload only: interpose-bots' comparison) costs
// duration x 20 x pose bytes. Finite motions at their natural duration.
TEST(WireSize, EachFiniteMotionCostsUnderAHundredthOfStreamingIt) {
  const double pose_bytes = static_cast<double>(segments()) * 4 * 2 + 3 * 4;
  struct Case {
    const char* name;
    pb::ParameterUpdate update;
  };
  // Anchors are sticky, so these are also what an avatar standing anywhere
  // sends; only its first motion after walking there carries the anchor
  // (below).
  const Case cases[] = {{"reach_motion", reach_motion({-0.25f, 1.15f, 0.4f})},
                        {"write HELLO", write("HELLO")},
                        {"helix 2 turns", helix()}};
  for (const Case& c : cases) {
    client::PreparedMotion prepared;
    ASSERT_TRUE(synthesizer().prepare(c.update, &prepared));
    const double duration = c.update.has_reach_motion() ? prepared.reach_motion.duration_seconds : prepared.path.duration_seconds;
    const double streamed = duration * 20.0 * pose_bytes;
    const double ratio = streamed / static_cast<double>(relayed_bytes(c.update));
    std::cout << c.name << ": " << duration << " s, " << relayed_bytes(c.update) << " B vs " << streamed
              << " B streamed: " << ratio << "x\n";
    EXPECT_GE(ratio, 100.0) << c.name;
  }
  pb::ParameterUpdate placed = reach_motion({-0.25f, 1.15f, 0.4f});
  *placed.mutable_anchor() = *client::make_anchor({25.0f, 1.2f, -40.0f}, 90.0, 0.0, nullptr);
  client::PreparedMotion prepared;
  ASSERT_TRUE(synthesizer().prepare(placed, &prepared));
  const double ratio = prepared.reach_motion.duration_seconds * 20.0 * pose_bytes / relayed_bytes(placed);
  std::cout << "first reach_motion after walking 47 m (anchor on the wire): " << ratio << "x\n";
  EXPECT_GE(ratio, 60.0);
}

TEST(StickyAnchor, AnUpdateWithoutAnchorKeepsThePreviousPlacementAndRestartsThePhase) {
  pb::ParameterUpdate previous = walk(3.0);
  *previous.mutable_anchor() = *client::make_anchor({4.0f, 0.3f, -2.0f}, 45.0, 0.7, nullptr);
  pb::ParameterUpdate next = reach_motion({-0.25f, 1.15f, 0.4f});
  wire::carry_anchor(previous, &next);
  ASSERT_TRUE(next.has_anchor());
  EXPECT_EQ(next.anchor().x_mm(), 4000);
  EXPECT_EQ(next.anchor().z_mm(), -2000);
  EXPECT_EQ(next.anchor().heading_cdeg(), 4500);
  EXPECT_EQ(next.anchor().phase_q16(), 0u);
  // An update's own anchor wins; without a previous anchor nothing is carried (the origin).
  pb::ParameterUpdate own = reach_pose({-0.2f, 1.2f, 0.35f});
  own.mutable_anchor()->set_x_mm(1);
  wire::carry_anchor(previous, &own);
  EXPECT_EQ(own.anchor().x_mm(), 1);
  pb::ParameterUpdate first = reach_pose({-0.2f, 1.2f, 0.35f});
  wire::carry_anchor(reach_pose({-0.1f, 1.2f, 0.35f}), &first);
  EXPECT_FALSE(first.has_anchor());
}

TEST(AnchorQuantization, RoundsAndWraps) {
  std::string error;
  const auto a = client::make_anchor({1.2344f, -0.0006f, 2.0f}, 190.0, 1.25, &error);
  ASSERT_TRUE(a) << error;
  EXPECT_EQ(a->x_mm(), 1234);
  EXPECT_EQ(a->y_mm(), -1);
  EXPECT_EQ(a->heading_cdeg(), -17000);
  EXPECT_EQ(a->phase_q16(), 16384u);
  const client::Placement p = client::placement_of(*a);
  EXPECT_DOUBLE_EQ(p.phase, 0.25);
  EXPECT_DOUBLE_EQ(p.heading_deg, -170.0);
  EXPECT_FALSE(client::make_anchor({std::nanf(""), 0, 0}, 0, 0, &error));
  EXPECT_NE(error.find("anchor x"), std::string::npos);
  EXPECT_FALSE(client::make_anchor({0, 0, 0}, INFINITY, 0, &error));
}

}  // namespace
}  // namespace interpose::testing
