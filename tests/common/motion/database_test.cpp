// Database::Create: accepts consistent data, rejects each kind of bad data with
// a message naming the grid / node / sample / segment; node_pose addressing.

#include "interpose/motion/database.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <random>

#include "interpose/motion/tracker_figure.h"
#include "interpose_test_helpers.h"
#include "motion_test_data.h"

namespace interpose::motion {
namespace {

RegularGrid grid_of(std::vector<GridAxis> axes) {
  std::string error;
  auto g = RegularGrid::Create(axes, &error);
  EXPECT_TRUE(g) << error;
  return *g;
}

// A static-pose grid (3 x 2 nodes) and a 4-sample finite motion grid (2 nodes),
// both over the tracker figure, with random valid poses.
std::vector<MotionGrid> good_grids() {
  std::mt19937 rng(41);
  const std::size_t segments = tracker_figure().segment_count();
  std::vector<MotionGrid> grids;
  grids.push_back(MotionGrid{.name = "reach",
                             .parameter_names = {"hand_x_m", "hand_y_m"},
                             .parameter_site = "right_hand",
                             .grid = grid_of({GridAxis{-0.5f, 0.5f, 3}, GridAxis{0.8f, 0.4f, 2}}),
                             .kind = MotionKind::kStaticPose,
                             .sample_count = 1,
                             .durations = std::vector<float>(6, 0.0f),
                             .key_times = {},
                             .cycle_displacements = {},
                             .poses = {}});
  grids.push_back(MotionGrid{.name = "walk",
                             .parameter_names = {"speed_m_s"},
                             .parameter_site = {},
                             .grid = grid_of({GridAxis{0.5f, 1.0f, 2}}),
                             .kind = MotionKind::kCycle,
                             .sample_count = 4,
                             .durations = {1.2f, 0.9f},
                             .key_times = {0.0f, 0.5f},
                             .cycle_displacements = {Vec3(0, 0, 0.6f), Vec3(0, 0, 0.9f)},
                             .poses = {}});
  MotionGrid& reach = grids[0];
  MotionGrid& walk = grids[1];
  for (MotionGrid* m : {&reach, &walk}) {
    const std::size_t poses = m->grid.node_count() * m->sample_count;
    for (std::size_t k = 0; k < poses; ++k) {
      const Pose pose = test_data::random_pose(rng, segments);
      const auto f = pose.view().floats();
      m->poses.insert(m->poses.end(), f.begin(), f.end());
    }
  }
  return grids;
}

TEST(DatabaseCreate, AcceptsConsistentDataAndAddressesNodePoses) {
  const auto grids = good_grids();
  std::string error;
  auto db = Database::Create(tracker_figure(), grids, &error);
  ASSERT_TRUE(db) << error;
  EXPECT_EQ(db->grids().size(), 2u);
  EXPECT_EQ(db->find_grid_index("walk"), 1u);
  EXPECT_EQ(db->find_grid("reach")->parameter_site, "right_hand");
  EXPECT_EQ(db->find_grid("nothing"), nullptr);
  EXPECT_EQ(db->floats_per_pose(), pose_float_count(6));
  EXPECT_EQ(db->grids()[1].sample_policy(), SamplePolicy::kWrap);
  EXPECT_EQ(db->grids()[0].sample_policy(), SamplePolicy::kClamp);
  // node 1, sample 3 of "walk" is the 8th pose of its array.
  const PoseConstView pose = db->node_pose(1, 1, 3);
  EXPECT_EQ(pose.segment_count, 6u);
  EXPECT_EQ(pose.data, db->grids()[1].poses.data() + 7 * pose_float_count(6));
  EXPECT_EQ(pose.orientation(2), PoseConstView({grids[1].poses.data() + 7 * pose_float_count(6), 6}).orientation(2));
  const std::size_t expected_bytes = sizeof(float) * (grids[0].poses.size() + 6 + grids[1].poses.size() + 2 + 2) +
                                     sizeof(Vec3) * 2;
  EXPECT_EQ(db->payload_bytes(), expected_bytes);
}

TEST(DatabaseCreate, AcceptsOneUnitCycleRotationPerNode) {
  auto grids = good_grids();
  grids[1].cycle_rotations = {Quat(1.0f, 0.0f, 0.0f, 0.0f), glm::angleAxis(0.3f, Vec3(0.0f, 1.0f, 0.0f))};
  std::string error;
  const auto db = Database::Create(tracker_figure(), grids, &error);
  ASSERT_TRUE(db) << error;
  EXPECT_EQ(db->grids()[1].cycle_rotations.size(), 2u);
  EXPECT_TRUE(db->grids()[0].cycle_rotations.empty()) << "empty means identity";
}

TEST(DatabaseCreate, RejectsEachKindOfBadData) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t floats = pose_float_count(6);
  // Float index of component c of segment s in pose k (node-major, sample-major).
  auto at = [floats](std::size_t k, std::size_t s, Component c) { return k * floats + float_index(s, c); };
  struct Case {
    const char* what;
    std::function<void(std::vector<MotionGrid>&)> mutate;
    std::vector<const char*> expect;  // every substring must appear in the error
  };
  const std::vector<Case> cases = {
      {"non-unit quaternion", [&](auto& g) { g[0].poses[at(4, 2, kQw)] += 0.5f; },
       {"grid 0 'reach'", "node 4", "sample 0", "segment 2", "unit"}},
      {"NaN quaternion", [&](auto& g) { g[1].poses[at(1 * 4 + 2, 5, kQx)] = nan; },
       {"grid 1 'walk'", "node 1", "sample 2", "segment 5", "not finite"}},
      {"NaN position", [&](auto& g) { g[1].poses[at(3, 0, kPy)] = nan; },
       {"grid 1 'walk'", "node 0", "sample 3", "segment 0", "position"}},
      {"bad padding lane position", [&](auto& g) { g[0].poses[at(5, 7, kPx)] = 0.1f; },
       {"grid 0 'reach'", "node 5", "segment 7", "padding"}},
      {"bad padding lane quaternion", [&](auto& g) { g[0].poses[at(0, 6, kQw)] = -1.0f; },
       {"grid 0 'reach'", "node 0", "segment 6", "padding"}},
      {"too few pose floats", [](auto& g) { g[0].poses.pop_back(); }, {"grid 0 'reach'", "pose floats"}},
      {"too many pose floats", [floats](auto& g) { g[1].poses.resize(g[1].poses.size() + floats); },
       {"grid 1 'walk'", "pose floats"}},
      {"too few durations", [](auto& g) { g[0].durations.pop_back(); }, {"grid 0 'reach'", "5 durations for 6 nodes"}},
      {"duplicate names", [](auto& g) { g[1].name = "reach"; }, {"grid 1 'reach'", "duplicate"}},
      {"empty name", [](auto& g) { g[1].name.clear(); }, {"grid 1 has an empty name"}},
      {"parameter names", [](auto& g) { g[0].parameter_names.pop_back(); }, {"grid 0 'reach'", "parameter name"}},
      {"unknown site", [](auto& g) { g[0].parameter_site = "tail"; }, {"grid 0 'reach'", "'tail'"}},
      {"zero samples", [](auto& g) { g[1].sample_count = 0; }, {"grid 1 'walk'", "sample_count"}},
      {"static with samples", [](auto& g) { g[0].sample_count = 2; }, {"grid 0 'reach'", "static-pose"}},
      {"unknown kind", [](auto& g) { g[1].kind = static_cast<MotionKind>(9); }, {"grid 1 'walk'", "kind"}},
      {"NaN duration", [nan](auto& g) { g[1].durations[1] = nan; }, {"grid 1 'walk'", "node 1", "duration"}},
      {"negative duration", [](auto& g) { g[0].durations[3] = -1.0f; }, {"grid 0 'reach'", "node 3", "duration"}},
      {"motion without duration", [](auto& g) { g[1].durations[0] = 0.0f; }, {"grid 1 'walk'", "node 0", "duration > 0"}},
      {"key time count", [](auto& g) { g[1].key_times.pop_back(); }, {"grid 1 'walk'", "key_times"}},
      {"key time range", [](auto& g) { g[1].key_times[1] = 1.5f; }, {"grid 1 'walk'", "node 1", "key time"}},
      {"key time NaN", [nan](auto& g) { g[1].key_times[0] = nan; }, {"grid 1 'walk'", "node 0", "key time"}},
      {"displacement count", [](auto& g) { g[1].cycle_displacements.push_back(Vec3(0.0f)); },
       {"grid 1 'walk'", "cycle_displacements"}},
      {"displacement NaN", [nan](auto& g) { g[1].cycle_displacements[1].z = nan; },
       {"grid 1 'walk'", "node 1", "displacement"}},
      {"rotation count", [](auto& g) { g[1].cycle_rotations = {Quat(1.0f, 0.0f, 0.0f, 0.0f)}; },
       {"grid 1 'walk'", "cycle_rotations", "has 1, nodes 2"}},
      {"non-unit rotation",
       [](auto& g) { g[1].cycle_rotations = {Quat(1.0f, 0.0f, 0.0f, 0.0f), Quat(0.9f, 0.0f, 0.1f, 0.0f)}; },
       {"grid 1 'walk'", "node 1", "cycle rotation", "unit"}},
      {"NaN rotation", [nan](auto& g) { g[1].cycle_rotations = {Quat(nan, 0.0f, 0.0f, 0.0f), Quat(1.0f, 0.0f, 0.0f, 0.0f)}; },
       {"grid 1 'walk'", "node 0", "cycle rotation"}},
  };
  for (const Case& c : cases) {
    auto grids = good_grids();
    c.mutate(grids);
    std::string error;
    EXPECT_FALSE(Database::Create(tracker_figure(), grids, &error)) << c.what;
    for (const char* expect : c.expect)
      EXPECT_NE(error.find(expect), std::string::npos)
          << c.what << ": error '" << error << "' should contain '" << expect << "'";
  }
}

}  // namespace
}  // namespace interpose::motion
