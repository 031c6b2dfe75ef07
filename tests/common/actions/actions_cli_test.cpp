// Runs the `interpose` executable: synth reach|helix|write and figures motions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace {

using interpose::testing::run_command;
using interpose::testing::fresh_dir;
using interpose::testing::slurp;

using ::testing::HasSubstr;

const std::string kCli = INTERPOSE_CLI_PATH;

TEST(ActionsCli, SynthReachWritesBvhAndCsvAndTheHandReachesTheTarget) {
  const auto dir = fresh_dir("interpose_actions_cli_reach");
  const auto [out, status] = run_command(kCli + " synth reach --target -0.15,1.25,0.38 --fps 60 --bvh " +
                                 (dir / "r.bvh").string() + " --csv " + (dir / "r.csv").string());
  ASSERT_EQ(status, 0) << out;
  EXPECT_THAT(out, HasSubstr("key-instant hand error"));
  EXPECT_THAT(out, HasSubstr("converged"));
  const std::string bvh = slurp(dir / "r.bvh");
  EXPECT_THAT(bvh, HasSubstr("HIERARCHY"));
  const auto frames_at = bvh.find("Frames: ");
  ASSERT_NE(frames_at, std::string::npos);
  const int frames = std::stoi(bvh.substr(frames_at + 8));
  EXPECT_THAT(out, HasSubstr(std::to_string(frames) + " frames at 60 Hz"));
  // CSV: header + one row per frame; the right hand passes through the target.
  std::ifstream csv(dir / "r.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  const auto hand_x = std::find(header.begin(), header.end(), "right_hand_x") - header.begin();
  ASSERT_LT(hand_x, static_cast<long>(header.size()));
  int rows = 0;
  double nearest = 1e9;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    for (std::stringstream r(line); std::getline(r, line, ',');) v.push_back(std::stod(line));
    ++rows;
    nearest = std::min(nearest, std::hypot(v[hand_x] + 0.15, v[hand_x + 1] - 1.25, v[hand_x + 2] - 0.38));
  }
  EXPECT_EQ(rows, frames);
  EXPECT_LT(nearest, 5e-4);
}

TEST(ActionsCli, SynthHelixAndWriteReportTheirErrors) {
  const auto dir = fresh_dir("interpose_actions_cli_paths");
  const auto [helix, helix_status] =
      run_command(kCli + " synth helix --centre -0.42,1.25,0.40 --radius 0.18 --pitch 0.03 --turns 1.5 --fps 30 --bvh " +
          (dir / "h.bvh").string());
  ASSERT_EQ(helix_status, 0) << helix;
  EXPECT_THAT(helix, HasSubstr("hand departs from the path by max"));
  EXPECT_THAT(helix, HasSubstr("outside the reach grid"));
  EXPECT_TRUE(std::filesystem::exists(dir / "h.bvh"));
  const auto [write, write_status] = run_command(kCli + " synth write --text HI --board-origin -0.05,1.12,0.42 --letter-height "
                                                "0.07 --fps 30 --bvh " + (dir / "w.bvh").string());
  ASSERT_EQ(write_status, 0) << write;
  EXPECT_THAT(write, HasSubstr("pen-down hand-to-path error"));
}

TEST(ActionsCli, BadOptionsFailWithAClearMessage) {
  const auto [v, vs] = run_command(kCli + " synth reach --target 1,x,2 --bvh /dev/null");
  EXPECT_NE(vs, 0);
  EXPECT_THAT(v, HasSubstr("--target"));
  const auto [r, rs] = run_command(kCli + " synth helix --centre 0,1,0.3 --radius 0 --pitch 0 --turns 1 --bvh /dev/null");
  EXPECT_NE(rs, 0);
  EXPECT_THAT(r, HasSubstr("radius"));
  const auto [t, ts] = run_command(kCli + " synth write --text 'A#' --board-origin 0,1.1,0.4 --letter-height 0.05 --bvh /dev/null");
  EXPECT_NE(ts, 0);
  EXPECT_THAT(t, HasSubstr("#"));
  EXPECT_NE(run_command(kCli + " synth reach --target 0,1,0.3 --fps 0 --bvh /dev/null").status, 0);
  EXPECT_NE(run_command(kCli + " synth reach --bvh /dev/null").status, 0);
}

TEST(ActionsCli, FiguresMotionsWritesFourSvgFiles) {
  const auto dir = fresh_dir("interpose_actions_cli_figures");
  const auto [out, status] = run_command(kCli + " figures motions --out " + dir.string());
  ASSERT_EQ(status, 0) << out;
  for (const char* name : {"reach_motions.svg", "helix.svg", "walk_cycles.svg", "writing.svg"}) {
    const std::string svg = slurp(dir / name);
    EXPECT_THAT(svg, HasSubstr("<svg")) << name;
    EXPECT_THAT(svg, HasSubstr("</svg>")) << name;
    EXPECT_THAT(svg, HasSubstr("<polyline")) << name;
  }
}

}  // namespace
