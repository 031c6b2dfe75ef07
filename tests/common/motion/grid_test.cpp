// RegularGrid (paper eq. 3): creation checks, lookup at / between / on the last
// node and outside (clamp reported), bad targets rejected, corner order.

#include "interpose/motion/grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace interpose::motion {
namespace {

RegularGrid make_grid(std::vector<GridAxis> axes) {
  std::string error;
  auto grid = RegularGrid::Create(axes, &error);
  EXPECT_TRUE(grid.has_value()) << error;
  return *grid;
}

TEST(RegularGridCreate, AcceptsOneToSixDimensions) {
  for (std::size_t p = 1; p <= kMaxGridDimensions; ++p) {
    std::vector<GridAxis> axes(p, GridAxis{0.0f, 0.5f, 3});
    std::string error;
    auto grid = RegularGrid::Create(axes, &error);
    ASSERT_TRUE(grid) << error;
    EXPECT_EQ(grid->dimensions(), p);
    EXPECT_EQ(grid->node_count(), static_cast<std::uint32_t>(std::pow(3, p)));
  }
}

TEST(RegularGridCreate, RejectsBadAxes) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    std::vector<GridAxis> axes;
    const char* expect;  // substring of the error
  };
  const std::vector<Case> cases = {
      {{}, "dimension count 0"},
      {std::vector<GridAxis>(7, GridAxis{}), "dimension count 7"},
      {{GridAxis{nan, 1.0f, 2}}, "axis 0: origin"},
      {{GridAxis{}, GridAxis{inf, 1.0f, 2}}, "axis 1: origin"},
      {{GridAxis{0.0f, 0.0f, 2}}, "axis 0: spacing"},
      {{GridAxis{0.0f, -1.0f, 2}}, "axis 0: spacing"},
      {{GridAxis{0.0f, nan, 2}}, "axis 0: spacing"},
      {{GridAxis{0.0f, inf, 2}}, "axis 0: spacing"},
      {{GridAxis{}, GridAxis{}, GridAxis{0.0f, 1.0f, 1}}, "axis 2: needs at least 2 nodes"},
      {{GridAxis{0.0f, 1.0f, 0}}, "axis 0: needs at least 2 nodes"},
      {{GridAxis{3e38f, 1e38f, 10}}, "axis 0: last node"},
      {std::vector<GridAxis>(6, GridAxis{0.0f, 1.0f, 65536}), "2^32"},
  };
  for (const Case& c : cases) {
    std::string error;
    EXPECT_FALSE(RegularGrid::Create(c.axes, &error)) << c.expect;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "error '" << error << "' should mention '" << c.expect << "'";
  }
  // A null error pointer is allowed.
  EXPECT_FALSE(RegularGrid::Create(std::vector<GridAxis>{}, nullptr));
}

TEST(RegularGridLocate, AtNodes) {
  const RegularGrid grid = make_grid({GridAxis{-1.0f, 0.25f, 9}, GridAxis{2.0f, 0.5f, 3}});
  for (std::uint32_t i = 0; i + 1 < 9; ++i) {
    for (std::uint32_t j = 0; j + 1 < 3; ++j) {
      const float target[2] = {-1.0f + 0.25f * static_cast<float>(i), 2.0f + 0.5f * static_cast<float>(j)};
      GridLocation loc;
      ASSERT_TRUE(grid.Locate(target, &loc));
      EXPECT_FALSE(loc.outside());
      EXPECT_EQ(loc.cell[0], i);
      EXPECT_EQ(loc.cell[1], j);
      EXPECT_EQ(loc.coefficient[0], 0.0f);
      EXPECT_EQ(loc.coefficient[1], 0.0f);
      EXPECT_EQ(loc.base_node, i + 9 * j);
    }
  }
}

TEST(RegularGridLocate, BetweenNodes) {
  const RegularGrid grid = make_grid({GridAxis{1.0f, 0.5f, 5}});
  const float target[1] = {2.3f};  // (2.3 - 1) / 0.5 = 2.6
  GridLocation loc;
  ASSERT_TRUE(grid.Locate(target, &loc));
  EXPECT_FALSE(loc.outside());
  EXPECT_EQ(loc.dimensions, 1u);
  EXPECT_EQ(loc.cell[0], 2u);
  EXPECT_NEAR(loc.coefficient[0], 0.6f, 1e-6f);
  EXPECT_EQ(loc.corner_count(), 2u);
  EXPECT_EQ(loc.corner_nodes[0], 2u);
  EXPECT_EQ(loc.corner_nodes[1], 3u);
  ASSERT_EQ(loc.coefficients().size(), 1u);
  EXPECT_EQ(loc.coefficients()[0], loc.coefficient[0]);
}

TEST(RegularGridLocate, OnTheLastNodeUsesTheLastCellWithUOne) {
  const RegularGrid grid = make_grid({GridAxis{0.0f, 0.1f, 11}, GridAxis{-2.0f, 1.0f, 2}});
  const float target[2] = {grid.axis(0).last(), -1.0f};
  GridLocation loc;
  ASSERT_TRUE(grid.Locate(target, &loc));
  EXPECT_FALSE(loc.outside()) << "the last node is inside the grid";
  EXPECT_EQ(loc.cell[0], 9u);
  EXPECT_EQ(loc.coefficient[0], 1.0f);
  EXPECT_EQ(loc.cell[1], 0u);
  EXPECT_EQ(loc.coefficient[1], 1.0f);
}

TEST(RegularGridLocate, OutsideIsClampedAndReported) {
  const RegularGrid grid = make_grid({GridAxis{0.0f, 1.0f, 4}, GridAxis{0.0f, 1.0f, 4}, GridAxis{0.0f, 1.0f, 4}});
  {
    const float target[3] = {-0.5f, 1.5f, 7.0f};
    GridLocation loc;
    ASSERT_TRUE(grid.Locate(target, &loc));
    EXPECT_TRUE(loc.outside());
    EXPECT_EQ(loc.outside_mask, 0b101u);
    EXPECT_EQ(loc.cell[0], 0u);
    EXPECT_EQ(loc.coefficient[0], 0.0f);
    EXPECT_EQ(loc.cell[1], 1u);
    EXPECT_NEAR(loc.coefficient[1], 0.5f, 1e-6f);
    EXPECT_EQ(loc.cell[2], 2u);
    EXPECT_EQ(loc.coefficient[2], 1.0f);
  }
  {
    const float target[3] = {1.0f, 1e30f, 2.0f};
    GridLocation loc;
    ASSERT_TRUE(grid.Locate(target, &loc));
    EXPECT_EQ(loc.outside_mask, 0b010u);
    EXPECT_EQ(loc.cell[1], 2u);
    EXPECT_EQ(loc.coefficient[1], 1.0f);
  }
}

TEST(RegularGridLocate, RejectsNaNWrongDimensionAndNullOutput) {
  const RegularGrid grid = make_grid({GridAxis{}, GridAxis{}});
  GridLocation loc;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float good[2] = {0.5f, 0.5f};
  const float with_nan[2] = {0.5f, nan};
  const float with_inf[2] = {inf, 0.5f};
  const float one[1] = {0.5f};
  const float three[3] = {0.5f, 0.5f, 0.5f};
  EXPECT_TRUE(grid.Locate(good, &loc));
  EXPECT_FALSE(grid.Locate(with_nan, &loc));
  EXPECT_FALSE(grid.Locate(with_inf, &loc));
  EXPECT_FALSE(grid.Locate(one, &loc));
  EXPECT_FALSE(grid.Locate(three, &loc));
  EXPECT_FALSE(grid.Locate(std::span<const float>{}, &loc));
  EXPECT_FALSE(grid.Locate(good, nullptr));
  EXPECT_NE(std::string(grid.Locate(with_nan, &loc).error).find("not finite"), std::string::npos);
  EXPECT_NE(std::string(grid.Locate(one, &loc).error).find("dimension"), std::string::npos);
}

TEST(RegularGridLocate, CornerNodesFollowTheDocumentedOrder) {
  const RegularGrid grid = make_grid({GridAxis{0.0f, 1.0f, 3}, GridAxis{0.0f, 1.0f, 4}, GridAxis{0.0f, 1.0f, 5}});
  EXPECT_EQ(grid.stride(0), 1u);
  EXPECT_EQ(grid.stride(1), 3u);
  EXPECT_EQ(grid.stride(2), 12u);
  const float target[3] = {1.5f, 2.25f, 0.75f};
  GridLocation loc;
  ASSERT_TRUE(grid.Locate(target, &loc));
  ASSERT_EQ(loc.corner_count(), 8u);
  for (std::uint32_t c = 0; c < 8; ++c) {
    const std::uint32_t node[3] = {1 + (c & 1), 2 + ((c >> 1) & 1), 0 + ((c >> 2) & 1)};
    EXPECT_EQ(loc.corner_nodes[c], grid.flat_index(node)) << "corner " << c;
  }
  EXPECT_EQ(loc.base_node, loc.corner_nodes[0]);
}

TEST(RegularGrid, NodeParameterInvertsFlatIndex) {
  const RegularGrid grid = make_grid({GridAxis{-1.0f, 0.5f, 3}, GridAxis{10.0f, 2.0f, 4}});
  for (std::uint32_t j = 0; j < 4; ++j) {
    for (std::uint32_t i = 0; i < 3; ++i) {
      const std::uint32_t node[2] = {i, j};
      float parameter[2];
      grid.node_parameter(grid.flat_index(node), parameter);
      EXPECT_FLOAT_EQ(parameter[0], -1.0f + 0.5f * static_cast<float>(i));
      EXPECT_FLOAT_EQ(parameter[1], 10.0f + 2.0f * static_cast<float>(j));
      GridLocation loc;
      ASSERT_TRUE(grid.Locate(parameter, &loc));
      // Node parameters land on their node (corner 0, or corner with u = 1 on the last node).
      const std::uint32_t corner = (i == 2 ? 1u : 0u) | (j == 3 ? 2u : 0u);
      EXPECT_EQ(loc.corner_nodes[corner], grid.flat_index(node));
    }
  }
}

}  // namespace
}  // namespace interpose::motion
