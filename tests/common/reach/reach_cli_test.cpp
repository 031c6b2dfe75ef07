// Runs the `interpose` executable: eval reach (text and --json) and figures reach.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.h"

namespace {

using interpose::testing::count_of;
using interpose::testing::run_command;

using ::testing::HasSubstr;

const std::string kCli = INTERPOSE_CLI_PATH;

TEST(ReachCli, EvalPrintsEveryModeAndJsonHasTheFigures) {
  const auto [text, status] = run_command(kCli + " eval reach --targets 200 --seed 3");
  ASSERT_EQ(status, 0) << text;
  for (const char* mode : {"direct", "limb_lengths", "iterative", "iterative_limb_lengths", "nearest_example"})
    EXPECT_THAT(text, HasSubstr(mode));
  EXPECT_THAT(text, HasSubstr("200 random targets"));
  const auto [json, json_status] = run_command(kCli + " eval reach --json --targets 200 --seed 3");
  ASSERT_EQ(json_status, 0) << json;
  EXPECT_EQ(json.front(), '{');
  for (const char* key : {"\"hand_error_mm\"", "\"p95\"", "\"ns_per_query\"", "\"limb_length_relative_error\"",
                          "\"iterations\"", "\"bytes\"", "\"build_ms\""})
    EXPECT_THAT(json, HasSubstr(key));
  EXPECT_EQ(count_of(json, "{"), count_of(json, "}"));
  EXPECT_THAT(json, HasSubstr("\"targets\": 200"));
}

TEST(ReachCli, EvalRejectsBadOptions) {
  EXPECT_NE(run_command(kCli + " eval reach --targets 0").status, 0);
  EXPECT_NE(run_command(kCli + " eval reach --tolerance-mm -1").status, 0);
  EXPECT_NE(run_command(kCli + " eval reach --no-such-option").status, 0);
}

TEST(ReachCli, FiguresWritesThreeSvgFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "interpose_reach_cli_figures";
  std::filesystem::remove_all(dir);
  const auto [output, status] = run_command(kCli + " figures reach --out " + dir.string());
  ASSERT_EQ(status, 0) << output;
  for (const char* name : {"reach_examples.svg", "reach_grid.svg", "reach_poses.svg"}) {
    std::ifstream file(dir / name);
    ASSERT_TRUE(file) << name;
    std::stringstream content;
    content << file.rdbuf();
    const std::string svg = content.str();
    EXPECT_THAT(svg, HasSubstr("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    EXPECT_THAT(svg, HasSubstr("</svg>"));
    const std::string file_name = name;
    std::size_t expected_circles = 0;
    if (file_name == "reach_examples.svg") expected_circles = 2u * 400u;  // every example, front + side
    if (file_name == "reach_grid.svg") expected_circles = 2u * 14u * 16u * 6u;  // every node, front + side
    if (file_name == "reach_poses.svg") expected_circles = 8u;  // a head per pose and view
    EXPECT_EQ(count_of(svg, "<circle"), expected_circles) << name;
  }
  EXPECT_NE(run_command(kCli + " figures reach").status, 0);  // --out is required
  std::filesystem::remove_all(dir);
}

}  // namespace
