// Import of the real capture in ../shared/mocap (see its MANIFEST.txt).
// Every case skips with a message when the directory is absent; the same
// features are covered without it by parse_test, convert_test and export_test.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "interpose/bvh/convert.h"
#include "interpose/bvh/discontinuity.h"
#include "interpose/bvh/export.h"
#include "interpose_test_helpers.h"

namespace interpose::bvh {
namespace {

using interpose::testing::VecNear;
using motion::Vec3;

#define REQUIRE_MOCAP(dir)                                                                  \
  const auto dir##_opt = interpose::testing::shared_mocap_dir();                            \
  if (!dir##_opt) GTEST_SKIP() << "../shared/mocap is absent: real-capture checks skipped"; \
  const std::filesystem::path dir = *dir##_opt

struct ManifestRow {
  std::string file;
  std::size_t frames = 0;
  double fps = 0;
  std::size_t joints = 0;
  std::optional<std::size_t> end_sites;
  std::size_t channels = 0;
  std::optional<std::string> root;
};

std::vector<std::string> split_bars(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, '|');) {
    const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

// Both tables of the MANIFEST: the main one (14 columns) and the slope clips (8).
std::vector<ManifestRow> read_manifest(const std::filesystem::path& dir) {
  std::ifstream in(dir / "MANIFEST.txt");
  std::vector<ManifestRow> rows;
  for (std::string line; std::getline(in, line);) {
    const auto c = split_bars(line);
    if (c.empty() || c[0].size() < 5 || c[0].substr(c[0].size() - 4) != ".bvh") continue;
    ManifestRow r;
    r.file = c[0];
    if (c.size() == 14) {
      r.frames = std::stoul(c[5]), r.fps = std::stod(c[6]), r.joints = std::stoul(c[8]);
      r.end_sites = std::stoul(c[9]), r.channels = std::stoul(c[10]), r.root = c[11];
    } else if (c.size() == 8) {
      r.frames = std::stoul(c[3]), r.fps = std::stod(c[4]), r.joints = std::stoul(c[5]), r.channels = std::stoul(c[6]);
    } else {
      ADD_FAILURE() << "unexpected MANIFEST row: " << line;
      continue;
    }
    rows.push_back(r);
  }
  return rows;
}

Clip import(const std::filesystem::path& path, ConvertOptions options = {}) {
  ParseError parse_error;
  const auto raw = load(path, &parse_error);
  if (!raw) throw std::runtime_error(parse_error.to_string());
  std::string error;
  auto clip = convert(*raw, options, &error);
  if (!clip) throw std::runtime_error(error);
  return std::move(*clip);
}

std::size_t index_of(const Clip& clip, const std::string& name) {
  const auto i = clip.skeleton.find_segment(name);
  if (!i) throw std::runtime_error("no joint " + name);
  return *i;
}

TEST(BvhRealData, EveryManifestFileParsesWithItsCounts) {
  REQUIRE_MOCAP(dir);
  const auto rows = read_manifest(dir);
  EXPECT_EQ(rows.size(), 28u);  // 24 + 4 slope clips
  for (const ManifestRow& row : rows) {
    SCOPED_TRACE(row.file);
    ParseError error;
    const auto raw = load(dir / row.file, &error);
    ASSERT_TRUE(raw) << error.to_string();
    EXPECT_EQ(raw->frame_count, row.frames);
    EXPECT_NEAR(1.0 / raw->frame_time, row.fps, 0.01);
    EXPECT_EQ(raw->joints.size(), row.joints);
    if (row.end_sites) {
      EXPECT_EQ(raw->end_sites.size(), *row.end_sites);
    }
    EXPECT_EQ(raw->channel_count, row.channels);
    if (row.root) {
      EXPECT_EQ(raw->joints[0].name, *row.root);
    }
    std::string convert_error;
    const auto clip = convert(*raw, {}, &convert_error);
    ASSERT_TRUE(clip) << convert_error;
    EXPECT_EQ(clip->poses.size(), row.frames);
    // Units: MANIFEST says cm for iClone, Bandai and subject 74; CMU units for 131.
    const LengthUnit expected = row.file.rfind("cmu_131", 0) == 0 ? LengthUnit::kCmuUnit : LengthUnit::kCentimetre;
    EXPECT_EQ(clip->unit, expected);
    // Translation rule: only the Bandai files store full local translations.
    EXPECT_EQ(clip->translation, row.file.rfind("bandai", 0) == 0 ? TranslationRule::kChannelsReplaceOffset
                                                                 : TranslationRule::kOffsetPlusChannels);
  }
}

TEST(BvhRealData, HandCheckedCmu131) {
  REQUIRE_MOCAP(dir);
  const Clip clip = import(dir / "cmu_131_01_start-walk-stop.bvh");
  constexpr float u = 0.0254f / 0.45f;  // CMU unit
  // Frame 0: Hips channels Xpos Ypos Zpos = 5.2300 16.9002 -33.8986, OFFSET 0:
  // Hips = (5.23, 16.9002, -33.8986) u = (0.295204, 0.953922, -1.913388) m.
  EXPECT_TRUE(VecNear(clip.poses[0].position(index_of(clip, "Hips")), Vec3(5.23f, 16.9002f, -33.8986f) * u, 1e-6f));
  // Hips rotation Z -5.4029, Y 9.8098, X 10.4956 (listed Zrotation Yrotation Xrotation):
  //   Rh = Rz(-5.4029) Ry(9.8098) Rx(10.4956)
  //      = [ 0.981001  0.123482  0.149631
  //         -0.092782  0.975978 -0.197125
  //         -0.170378  0.179497  0.968892]
  // LHipJoint: OFFSET 0, rotation 0 0 0 -> at Hips with Rh.
  // LeftHip OFFSET (1.24777, -1.64261, 0.71711):
  //   Rh * OFFSET = (0.981001*1.24777 + 0.123482*-1.64261 + 0.149631*0.71711,
  //                  -0.092782*1.24777 + 0.975978*-1.64261 + -0.197125*0.71711,
  //                  -0.170378*1.24777 + 0.179497*-1.64261 + 0.968892*0.71711)
  //               = (1.128534, -1.860282, 0.187367)
  //   LeftHip = (5.23 + 1.128534, 16.9002 - 1.860282, -33.8986 + 0.187367)
  //           = (6.358534, 15.039918, -33.711233) u = (0.358904, 0.848920, -1.902812) m.
  EXPECT_TRUE(VecNear(clip.poses[0].position(index_of(clip, "LHipJoint")), Vec3(5.23f, 16.9002f, -33.8986f) * u, 1e-6f));
  EXPECT_TRUE(VecNear(clip.poses[0].position(index_of(clip, "LeftHip")), Vec3(0.358904f, 0.848920f, -1.902812f), 2e-6f));
}

TEST(BvhRealData, HandCheckedIclone) {
  REQUIRE_MOCAP(dir);
  const Clip clip = import(dir / "cmu_007_01_walk_iclone.bvh");
  // Frame 0: RL_BoneRoot channels Xpos Ypos Zpos Zrot Yrot Xrot =
  //   -0.074145 -0.000000 0.507424 0.000000 4.947433 -89.999977, OFFSET 0:
  //   root = (-0.074145, 0, 0.507424) cm.
  // Rr = Rz(0) Ry(4.947433) Rx(-89.999977)
  //    = [ 0.996274 -0.086242  0.000000
  //        0.000000  0.000000  1.000000
  //       -0.086242 -0.996274  0.000000]   (the iClone root turns Z-up into Y-up)
  // CC_Base_Hip OFFSET (0, 0, 105.214241): Rr * OFFSET = (0.000000, 105.214241, 0.000042)
  //   Hip = (-0.074145, 105.214241, 0.507466) cm.
  EXPECT_TRUE(VecNear(clip.poses[0].position(index_of(clip, "RL_BoneRoot")), Vec3(-0.00074145f, 0.0f, 0.00507424f), 1e-7f));
  EXPECT_TRUE(VecNear(clip.poses[0].position(index_of(clip, "CC_Base_Hip")), Vec3(-0.00074141f, 1.05214241f, 0.00507466f), 2e-6f));
}

TEST(BvhRealData, HandCheckedSlopeClip) {
  REQUIRE_MOCAP(dir);
  // Mixed line endings; root Zrotation Yrotation Xrotation, joints Zrotation Xrotation Yrotation.
  const Clip clip = import(dir / "cmu_074_14_walk-up-slope-1.bvh");
  EXPECT_EQ(clip.unit, LengthUnit::kCentimetre);
  // Frame 0: hip channels 39.1951 85.5886 213.005 | 0 0 0: hip = (39.1951, 85.5886, 213.005) cm, identity.
  // abdomen OFFSET (0, 20.6881, -0.73152): abdomen = (39.1951, 106.2767, 212.27348).
  // abdomen rotation Z 2.72258, X 0.000518373, Y 0.0736201: Ra = Rz Rx Ry
  //   = [0.998870 -0.047500 0.001284; 0.047500 0.998871 0.000052; -0.001285 0.000009 0.999999]
  // chest OFFSET (0, 11.7043, -0.48768):
  //   Ra * OFFSET = (-0.047500*11.7043 + 0.001284*-0.48768, 0.998871*11.7043 + 0.000052*-0.48768,
  //                  0.000009*11.7043 + 0.999999*-0.48768) = (-0.556582, 11.691063, -0.487574)
  //   chest = (38.638518, 117.967763, 211.785906) cm.
  const motion::Pose& p = clip.poses[0];
  EXPECT_TRUE(VecNear(p.position(index_of(clip, "hip")), Vec3(0.391951f, 0.855886f, 2.13005f), 1e-6f));
  EXPECT_TRUE(VecNear(p.position(index_of(clip, "abdomen")), Vec3(0.391951f, 1.062767f, 2.1227348f), 1e-6f));
  EXPECT_TRUE(VecNear(p.position(index_of(clip, "chest")), Vec3(0.38638518f, 1.17967763f, 2.11785906f), 2e-6f));
}

TEST(BvhRealData, HandCheckedBandaiIsNotDoubled) {
  REQUIRE_MOCAP(dir);
  const Clip clip = import(dir / "bandai2_walk_normal_001.bvh");
  ASSERT_EQ(clip.translation, TranslationRule::kChannelsReplaceOffset);
  // Frame 0: joint_Root channels all 0 -> root at the origin, identity.
  // Hips channels Xpos Ypos Zpos = 1.120560 93.148800 -543.347000 (its OFFSET
  // -0.726466 93.3139 -2.00062 is NOT added): Hips = (1.12056, 93.1488, -543.347) cm.
  const std::size_t hips = index_of(clip, "Hips"), spine = index_of(clip, "Spine");
  EXPECT_TRUE(VecNear(clip.poses[0].position(hips), Vec3(0.0112056f, 0.931488f, -5.43347f), 1e-6f));
  // Hips rotation Zrot Xrot Yrot = 90.2825 -6.48326 0.618737: R = Rz(a) Rx(b) Ry(c).
  // Spine channels (15.7357, 0.000005, -0.000001) ~ (15.7357, 0, 0):
  //   Ry(0.618737) (1,0,0) = (cos c, 0, -sin c) = (0.999942, 0, -0.010799)
  //   Rx(-6.48326): y' = y cos b - z sin b = 0 - (-0.010799)(-0.112903) = -0.001219
  //                 z' = y sin b + z cos b = -0.010799 * 0.993605 = -0.010730
  //   Rz(90.2825): x'' = x cos a - y' sin a = 0.999942*(-0.004930) + 0.001219*0.999988 = -0.003711
  //                y'' = x sin a + y' cos a = 0.999930 + 0.000006 = 0.999936
  //   R (15.7357,0,0) = 15.7357 * (-0.003711, 0.999936, -0.010730) = (-0.05840, 15.73469, -0.16885)
  //   Spine = (1.12056 - 0.05840, 93.1488 + 15.73469, -543.347 - 0.16885)
  //         = (1.06216, 108.88349, -543.51585) cm.
  EXPECT_TRUE(VecNear(clip.poses[0].position(spine), Vec3(0.0106216f, 1.0888349f, -5.4351585f), 2e-6f));

  // Plausible, single-length bones over the whole clip.
  const std::size_t thigh = index_of(clip, "UpperLeg_L"), knee = index_of(clip, "LowerLeg_L"),
                    ankle = index_of(clip, "Foot_L"), head = index_of(clip, "Head");
  for (std::size_t f = 0; f < clip.poses.size(); f += 10) {
    const motion::Pose& p = clip.poses[f];
    EXPECT_NEAR(glm::length(p.position(knee) - p.position(thigh)), 0.39f, 0.05f) << "frame " << f;
    EXPECT_NEAR(glm::length(p.position(ankle) - p.position(knee)), 0.41f, 0.05f) << "frame " << f;
    EXPECT_GT(p.position(head).y, 1.3f);
    EXPECT_LT(p.position(head).y, 1.6f);
  }
  // The standing figure at frame 0 spans about a body height (head joint to toes).
  EXPECT_GT(clip.figure_extent_units * clip.units_to_metres, 1.3f);
  EXPECT_LT(clip.figure_extent_units * clip.units_to_metres, 1.9f);

  // The rest pose (OFFSETs) is a T-pose: its span, about the body height.
  ParseError parse_error;
  const auto raw = load(dir / "bandai2_walk_normal_001.bvh", &parse_error);
  ASSERT_TRUE(raw) << parse_error.to_string();
  float lo = INFINITY, hi = -INFINITY;
  for (const Vec3& p : rest_positions(*raw)) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
  EXPECT_GT((hi - lo) * clip.units_to_metres, 1.6f);
  EXPECT_LT((hi - lo) * clip.units_to_metres, 1.9f);

  // The additive reading doubles the thigh, as the MANIFEST warns.
  ConvertOptions additive;
  additive.translation = TranslationRule::kOffsetPlusChannels;
  const Clip doubled = import(dir / "bandai2_walk_normal_001.bvh", additive);
  EXPECT_NEAR(glm::length(doubled.poses[0].position(knee) - doubled.poses[0].position(thigh)),
              2.0f * glm::length(clip.poses[0].position(knee) - clip.poses[0].position(thigh)), 1e-4f);
}

TEST(BvhRealData, FeetReachTheFloorOnLevelWalks) {
  REQUIRE_MOCAP(dir);
  // Lowest joint or End Site over each clip: near y = 0 when units and the
  // translation rule are right (a doubled or mis-scaled figure floats or sinks).
  for (const char* file : {"cmu_131_01_start-walk-stop.bvh", "cmu_007_01_walk_iclone.bvh", "bandai2_walk_normal_001.bvh",
                           "bandai1_walk_normal_001.bvh", "cmu_074_01_walk-level-stiff.bvh"}) {
    SCOPED_TRACE(file);
    const Clip clip = import(dir / file);
    float lowest = INFINITY, highest = -INFINITY;
    for (const motion::Pose& p : clip.poses) {
      for (std::size_t i = 0; i < clip.skeleton.segment_count(); ++i) {
        lowest = std::min(lowest, p.position(i).y);
        highest = std::max(highest, p.position(i).y);
      }
      for (const auto& site : clip.skeleton.sites())
        lowest = std::min(lowest, motion::transform_point(p, static_cast<std::size_t>(site.segment), site.offset).y);
    }
    EXPECT_NEAR(lowest, 0.0f, 0.1f);
    EXPECT_GT(highest - lowest, 1.3f);  // Bandai's top joint is the head base, ~1.4 m
    EXPECT_LT(highest - lowest, 2.0f);
  }
}

TEST(BvhRealData, RootJumpsOfTheIcloneClips) {
  REQUIRE_MOCAP(dir);
  // MANIFEST: 007_04 and 007_12 jump ~2.1 m / ~2.6 m from frame 0 to 1; the others move smoothly.
  const std::map<std::string, float> jumping{{"cmu_007_04_slow-walk_iclone.bvh", 2.1f},
                                             {"cmu_007_12_brisk-walk_iclone.bvh", 2.6f}};
  for (const ManifestRow& row : read_manifest(dir)) {
    SCOPED_TRACE(row.file);
    const Clip clip = import(dir / row.file);
    // The body root: Hips for Bandai (its joint_Root stays at the origin), CC_Base_Hip for iClone.
    const std::size_t body = body_root(clip.skeleton);
    const std::string expected_body = row.file.rfind("bandai", 0) == 0  ? "Hips"
                                      : row.file.find("iclone") != std::string::npos ? "CC_Base_Hip"
                                      : row.file.rfind("cmu_074", 0) == 0 ? "hip"
                                                                          : "Hips";
    EXPECT_EQ(clip.skeleton.segment(body).name, expected_body);
    JumpOptions options;
    options.segment = body;
    const auto jumps = find_position_jumps(clip.poses, clip.frame_time, options);
    const auto it = jumping.find(row.file);
    if (it == jumping.end()) {
      EXPECT_TRUE(jumps.empty()) << jumps.size() << " jumps, first at frame " << jumps[0].frame;
      continue;
    }
    ASSERT_EQ(jumps.size(), 1u);
    EXPECT_EQ(jumps[0].frame, 1u);
    EXPECT_NEAR(jumps[0].distance, it->second, 0.1f);
  }
}

TEST(BvhRealData, ExportRoundTripsRealClips) {
  REQUIRE_MOCAP(dir);
  for (const char* file : {"cmu_131_01_start-walk-stop.bvh", "cmu_003_01_walk-uneven-terrain_iclone.bvh",
                           "bandai2_walk-turn-left_normal_001.bvh", "cmu_074_14_walk-up-slope-1.bvh"}) {
    SCOPED_TRACE(file);
    const Clip first = import(dir / file);
    for (EulerOrder order : {EulerOrder::kZXY, EulerOrder::kZYX}) {
      std::ostringstream out;
      std::string error;
      ExportOptions options;
      options.order = order;
      ASSERT_TRUE(write_bvh(out, first.skeleton, first.poses, first.frame_time, options, &error)) << error;
      ParseError parse_error;
      const auto raw = parse(out.str(), "roundtrip.bvh", &parse_error);
      ASSERT_TRUE(raw) << parse_error.to_string();
      const auto second = convert(*raw, {}, &error);
      ASSERT_TRUE(second) << error;
      EXPECT_EQ(second->unit, LengthUnit::kMetre);
      ASSERT_EQ(second->poses.size(), first.poses.size());
      float worst = 0.0f;
      for (std::size_t i = 0; i < first.skeleton.segment_count(); ++i) {
        const std::size_t j = *second->skeleton.find_segment(first.skeleton.segment(i).name);
        for (std::size_t f = 0; f < first.poses.size(); ++f)
          worst = std::max(worst, glm::length(second->poses[f].position(j) - first.poses[f].position(i)));
      }
      // Float precision over chains of up to ~20 joints and several metres of travel.
      EXPECT_LT(worst, 2e-5f);
    }
  }
}

}  // namespace
}  // namespace interpose::bvh
