// Skeleton::Create rejects every kind of bad definition with a message naming
// the segment or site; the built-in tracker figure is valid and as documented.

#include "interpose/motion/skeleton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "interpose/motion/tracker_figure.h"

namespace interpose::motion {
namespace {

std::vector<SegmentDef> good_segments() {
  return {
      {"root", -1, LinkKind::kRigid, Vec3(0.0f), 0.0f, Vec3(0, -1, 0)},
      {"spine", 0, LinkKind::kLine, Vec3(0.0f, 0.1f, 0.0f), 0.3f, Vec3(0, 1, 0)},
      {"head", 1, LinkKind::kRigid, Vec3(0.0f, 0.2f, 0.0f), 0.0f, Vec3(0, -1, 0)},
  };
}
std::vector<SiteDef> good_sites() { return {{"nose", 2, Vec3(0.0f, 0.1f, 0.1f)}}; }

TEST(SkeletonCreate, AcceptsAValidDefinition) {
  std::string error;
  auto skeleton = Skeleton::Create(good_segments(), good_sites(), &error);
  ASSERT_TRUE(skeleton) << error;
  EXPECT_EQ(skeleton->segment_count(), 3u);
  EXPECT_EQ(skeleton->find_segment("head"), 2u);
  EXPECT_FALSE(skeleton->find_segment("tail"));
  EXPECT_EQ(skeleton->find_site("nose"), 0u);
  EXPECT_FALSE(skeleton->find_site("ear"));
  EXPECT_EQ(skeleton->rest_translation(1), Vec3(0.0f, 0.4f, 0.0f));  // attach + length * direction
  EXPECT_EQ(skeleton->rest_translation(2), Vec3(0.0f, 0.2f, 0.0f));  // rigid: attach
}

TEST(SkeletonCreate, RejectsEachBadDefinition) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* what;
    std::function<void(std::vector<SegmentDef>&, std::vector<SiteDef>&)> mutate;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"no segments", [](auto& s, auto&) { s.clear(); }, "no segments"},
      {"too many", [](auto& s, auto&) {
         for (int i = 0; i < 4100; ++i) {
           SegmentDef extra;
           extra.name = std::to_string(i);
           extra.name.insert(0, "extra_");  // (not operator+: GCC 12 -Wrestrict false positive)
           extra.parent = 0;
           s.push_back(extra);
         }
       }, "too many segments"},
      {"empty name", [](auto& s, auto&) { s[1].name.clear(); }, "segment 1 has an empty name"},
      {"duplicate name", [](auto& s, auto&) { s[2].name = "root"; }, "segment 2 'root': duplicate name"},
      {"root has a parent", [](auto& s, auto&) { s[0].parent = 0; }, "segment 0 'root'"},
      {"second root", [](auto& s, auto&) { s[1].parent = -1; }, "segment 1 'spine': parent -1"},
      {"self parent", [](auto& s, auto&) { s[1].parent = 1; }, "segment 1 'spine': parent 1"},
      {"forward parent", [](auto& s, auto&) { s[1].parent = 2; }, "segment 1 'spine': parent 2"},
      {"parent out of range", [](auto& s, auto&) { s[2].parent = 99; }, "segment 2 'head': parent 99"},
      {"NaN attach", [nan](auto& s, auto&) { s[2].attach.y = nan; }, "segment 2 'head': attach"},
      {"infinite attach", [inf](auto& s, auto&) { s[1].attach.x = inf; }, "segment 1 'spine': attach"},
      {"zero line length", [](auto& s, auto&) { s[1].length = 0.0f; }, "segment 1 'spine': line length"},
      {"negative line length", [](auto& s, auto&) { s[1].length = -0.3f; }, "segment 1 'spine': line length"},
      {"NaN line length", [nan](auto& s, auto&) { s[1].length = nan; }, "segment 1 'spine': line length"},
      {"infinite line length", [inf](auto& s, auto&) { s[1].length = inf; }, "segment 1 'spine': line length"},
      {"non-unit rest direction", [](auto& s, auto&) { s[1].rest_direction = Vec3(0, 2, 0); }, "segment 1 'spine': rest_direction"},
      {"zero rest direction", [](auto& s, auto&) { s[1].rest_direction = Vec3(0.0f); }, "segment 1 'spine': rest_direction"},
      {"NaN rest direction", [nan](auto& s, auto&) { s[1].rest_direction = Vec3(nan, 0, 0); }, "segment 1 'spine': rest_direction"},
      {"unknown link", [](auto& s, auto&) { s[2].link = static_cast<LinkKind>(7); }, "segment 2 'head': unknown link"},
      {"site empty name", [](auto&, auto& t) { t[0].name.clear(); }, "site 0 has an empty name"},
      {"site duplicate", [](auto&, auto& t) { t.push_back({"nose", 1, Vec3(0.0f)}); }, "site 1 'nose': duplicate"},
      {"site segment negative", [](auto&, auto& t) { t[0].segment = -1; }, "site 0 'nose': segment index -1"},
      {"site segment too large", [](auto&, auto& t) { t[0].segment = 3; }, "site 0 'nose': segment index 3"},
      {"site NaN offset", [nan](auto&, auto& t) { t[0].offset.z = nan; }, "site 0 'nose': offset"},
  };
  for (const Case& c : cases) {
    auto segments = good_segments();
    auto sites = good_sites();
    c.mutate(segments, sites);
    std::string error;
    EXPECT_FALSE(Skeleton::Create(segments, sites, &error)) << c.what;
    EXPECT_NE(error.find(c.expect), std::string::npos)
        << c.what << ": error '" << error << "' should contain '" << c.expect << "'";
  }
}

TEST(TrackerFigure, IsTheSixSegmentFigureOfThePaper) {
  const Skeleton& figure = tracker_figure();
  ASSERT_EQ(figure.segment_count(), tracker::kSegmentCount);
  EXPECT_EQ(figure.find_segment("hips"), tracker::kHips);
  EXPECT_EQ(figure.find_segment("chest"), tracker::kChest);
  EXPECT_EQ(figure.find_segment("left_lower_arm"), tracker::kLeftLowerArm);
  EXPECT_EQ(figure.find_segment("right_lower_arm"), tracker::kRightLowerArm);
  EXPECT_EQ(figure.find_segment("left_lower_leg"), tracker::kLeftLowerLeg);
  EXPECT_EQ(figure.find_segment("right_lower_leg"), tracker::kRightLowerLeg);
  for (const char* site : {"left_hand", "right_hand", "left_foot", "right_foot", "head"})
    EXPECT_TRUE(figure.find_site(site)) << site;
  // Upper arms, thighs and torso are lines of fixed length.
  EXPECT_EQ(figure.segment(tracker::kChest).link, LinkKind::kLine);
  EXPECT_FLOAT_EQ(figure.segment(tracker::kChest).length, tracker::kTorsoLength);
  EXPECT_FLOAT_EQ(figure.segment(tracker::kLeftLowerArm).length, tracker::kUpperArmLength);
  EXPECT_FLOAT_EQ(figure.segment(tracker::kRightLowerLeg).length, tracker::kThighLength);
  EXPECT_EQ(figure.segment(tracker::kLeftLowerArm).parent, static_cast<int>(tracker::kChest));
  EXPECT_EQ(figure.segment(tracker::kLeftLowerLeg).parent, static_cast<int>(tracker::kHips));
  // Recreating from its own definition succeeds and compares equal.
  std::string error;
  auto copy = Skeleton::Create({figure.segments().begin(), figure.segments().end()},
                               {figure.sites().begin(), figure.sites().end()}, &error);
  ASSERT_TRUE(copy) << error;
  EXPECT_EQ(*copy, figure);
}

}  // namespace
}  // namespace interpose::motion
