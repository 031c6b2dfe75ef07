// Text layout into a timed hand path: on the board while the pen is down,
// off it while up, letter height, board orientation, timing, errors.
#include <gtest/gtest.h>

#include <cmath>

#include "interpose/writing/layout.h"
#include "interpose_test_helpers.h"

namespace interpose::writing {
namespace {

using interpose::testing::VecNear;
using motion::Quat;
using motion::Vec3;

HandPath layout_or_die(std::string_view text, const Board& board = {}, const LayoutOptions& options = {}) {
  std::string error;
  auto path = layout_text(text, board, options, &error);
  EXPECT_TRUE(path) << error;
  if (!path) throw std::runtime_error(error);
  return std::move(*path);
}

std::string layout_error(std::string_view text, const Board& board = {}, const LayoutOptions& options = {}) {
  std::string error;
  EXPECT_FALSE(layout_text(text, board, options, &error)) << text;
  return error;
}

float height_above(const Board& b, const Vec3& p) { return glm::dot(p - b.origin, b.normal()); }

TEST(WritingLayout, PenDownStaysOnTheBoardPenUpLeavesIt) {
  const Board board{Vec3(0.3f, 1.2f, 0.5f), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  LayoutOptions options;
  options.lift = 0.02f;
  const HandPath path = layout_or_die("HELLO WORLD 42", board, options);
  ASSERT_GE(path.points.size(), 2u);
  EXPECT_FALSE(path.points.front().on_board);
  EXPECT_FALSE(path.points.back().on_board);
  std::size_t down = 0, up = 0, pen_downs = 0;
  for (std::size_t k = 0; k < path.points.size(); ++k) {
    const PathPoint& p = path.points[k];
    if (p.on_board) {
      EXPECT_NEAR(height_above(board, p.position), 0.0f, 1e-5f) << k;
      EXPECT_GE(p.character, 0);
    } else {
      EXPECT_NEAR(height_above(board, p.position), options.lift, 1e-5f) << k;  // lifted exactly by `lift`
      EXPECT_EQ(p.character, -1);
    }
    if (k == 0) continue;
    const PathPoint& a = path.points[k - 1];
    if (!a.on_board && p.on_board) ++pen_downs;
    if (a.on_board && p.on_board) {
      ++down;
      EXPECT_EQ(a.character, p.character);  // a stroke never runs from one letter to the next
    } else {
      ++up;
    }
    // Samples inside a segment: pen-down ones on the board, pen-up ones off it
    // (except at their ends).
    for (float u : {0.25f, 0.5f, 0.75f}) {
      const HandSample s = sample_path(path, a.time + u * (p.time - a.time));
      EXPECT_EQ(s.pen_down, a.on_board && p.on_board);
      if (s.pen_down) {
        EXPECT_NEAR(height_above(board, s.position), 0.0f, 1e-5f);
      } else {
        EXPECT_GT(height_above(board, s.position), 0.2f * options.lift);
      }
    }
  }
  // The pen goes down once per stroke, and leaves the board after each.
  std::size_t strokes = 0;
  for (char c : std::string_view("HELLOWORLD42")) strokes += find_glyph(c)->strokes.size();
  EXPECT_EQ(strokes, 18u);
  EXPECT_EQ(pen_downs, strokes);
  EXPECT_GE(up, 2 * strokes);  // at least a lift and a drop per stroke
  EXPECT_GT(down, 100u);
}

TEST(WritingLayout, LetterHeightIsHonoured) {
  for (float h : {0.05f, 0.1f, 0.3f}) {
    LayoutOptions options;
    options.letter_height = h;
    const HandPath path = layout_or_die("HIXT", {}, options);
    float lo = INFINITY, hi = -INFINITY;
    for (const PathPoint& p : path.points)
      if (p.on_board) lo = std::min(lo, p.position.y), hi = std::max(hi, p.position.y);
    EXPECT_NEAR(lo, 0.0f, 1e-6f);
    EXPECT_NEAR(hi, h, 1e-6f);
    // Width: H 0.6 + I 0.3 + X 0.6 + T 0.6 em plus three gaps of 0.2 em.
    EXPECT_NEAR(path.width, h * (2.1f + 0.6f), 1e-5f);
  }
}

TEST(WritingLayout, BoardOrientationIsHonoured) {
  // The same text on a board turned and moved: every point is the rigid
  // transform of the point on the canonical board (origin 0, x right, y up).
  const HandPath flat = layout_or_die("AZ09");
  const Quat q = glm::normalize(Quat(0.8f, 0.3f, -0.4f, 0.2f));
  const Vec3 at(1.0f, 1.5f, -0.3f);
  const Board turned = Board::FromPose(at, q);
  const HandPath path = layout_or_die("AZ09", turned);
  ASSERT_EQ(path.points.size(), flat.points.size());
  for (std::size_t k = 0; k < path.points.size(); ++k) {
    EXPECT_TRUE(VecNear(path.points[k].position, at + q * flat.points[k].position, 1e-5f)) << k;
    EXPECT_EQ(path.points[k].on_board, flat.points[k].on_board);
    EXPECT_NEAR(path.points[k].time, flat.points[k].time, 1e-5);  // float segment lengths
  }
  // A vertical wall facing -x: right = +z, up = +y, normal = right x up = -x.
  const Board wall{Vec3(2, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0)};
  EXPECT_TRUE(VecNear(wall.normal(), Vec3(-1, 0, 0), 1e-6f));
  for (const PathPoint& p : layout_or_die("W", wall).points) {
    if (p.on_board) {
      EXPECT_NEAR(p.position.x, 2.0f, 1e-6f);
    } else {
      EXPECT_NEAR(p.position.x, 2.0f - 0.03f, 1e-6f);
    }
  }
  // Non-unit right/up are normalized.
  const Board scaled{Vec3(0), Vec3(3, 0, 0), Vec3(0, 0.5f, 0)};
  const HandPath same = layout_or_die("AZ09", scaled);
  for (std::size_t k = 0; k < same.points.size(); ++k)
    EXPECT_TRUE(VecNear(same.points[k].position, flat.points[k].position, 1e-6f));
}

TEST(WritingLayout, TimesFollowTheSpeeds) {
  LayoutOptions options;
  options.pen_speed = 0.1f;
  options.travel_speed = 0.5f;
  options.start = Vec3(0.2f, -0.4f, 0.6f);
  const HandPath path = layout_or_die("K7", {}, options);
  EXPECT_TRUE(VecNear(path.points.front().position, *options.start, 0.0f));
  EXPECT_EQ(path.points.front().time, 0.0);
  double expected = 0.0;
  for (std::size_t k = 1; k < path.points.size(); ++k) {
    const PathPoint& a = path.points[k - 1];
    const PathPoint& b = path.points[k];
    const double d = glm::length(b.position - a.position);
    expected += d / ((a.on_board && b.on_board) ? 0.1 : 0.5);
    EXPECT_GT(b.time, a.time);
    EXPECT_NEAR(b.time, expected, 1e-5);
  }
  EXPECT_NEAR(path.duration, expected, 1e-5);
  // Sampling: vertices at their times, clamped outside.
  for (std::size_t k = 0; k < path.points.size(); k += 7)
    EXPECT_TRUE(VecNear(sample_path(path, path.points[k].time).position, path.points[k].position, 1e-6f));
  EXPECT_TRUE(VecNear(sample_path(path, -1.0).position, *options.start, 0.0f));
  EXPECT_TRUE(VecNear(sample_path(path, path.duration + 5).position, path.points.back().position, 0.0f));
  // Faster pen, shorter path in time.
  options.pen_speed = 0.2f;
  EXPECT_LT(layout_or_die("K7", {}, options).duration, path.duration);
}

TEST(WritingLayout, SamplingAtAFrameRate) {
  const HandPath path = layout_or_die("OK");
  const auto frames = sample_path_at_rate(path, 60.0);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(std::ceil(path.duration * 60.0)) + 1);
  EXPECT_TRUE(VecNear(frames.front().position, path.points.front().position, 0.0f));
  EXPECT_TRUE(VecNear(frames.back().position, path.points.back().position, 0.0f));
  std::size_t down = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const HandSample s = sample_path(path, std::min(path.duration, k / 60.0));
    EXPECT_EQ(frames[k].position, s.position);
    EXPECT_EQ(frames[k].pen_down, s.pen_down);
    down += frames[k].pen_down;
    // Consecutive frames are at most one frame of the faster speed apart.
    if (k > 0) {
      EXPECT_LE(glm::length(frames[k].position - frames[k - 1].position), 0.3f / 60.0f + 1e-6f);
    }
  }
  EXPECT_GT(down, frames.size() / 3);
  EXPECT_TRUE(sample_path_at_rate(path, 0.0).empty());
  EXPECT_TRUE(sample_path_at_rate(path, NAN).empty());
}

TEST(WritingLayout, SpacesAdvanceWithoutInk) {
  LayoutOptions options;
  const HandPath together = layout_or_die("AB", {}, options);
  const HandPath apart = layout_or_die("A  B", {}, options);
  EXPECT_NEAR(apart.width - together.width, 2 * options.space_width * options.letter_height, 1e-6f);
  // Leading spaces shift the text along right.
  const HandPath shifted = layout_or_die(" A", {}, options);
  const HandPath plain = layout_or_die("A", {}, options);
  ASSERT_EQ(shifted.points.size(), plain.points.size());
  EXPECT_NEAR(shifted.points[1].position.x - plain.points[1].position.x, options.space_width * options.letter_height, 1e-6f);
  // Lower case writes the capitals.
  const HandPath lower = layout_or_die("ab", {}, options);
  ASSERT_EQ(lower.points.size(), together.points.size());
  for (std::size_t k = 0; k < lower.points.size(); ++k)
    EXPECT_EQ(lower.points[k].position, together.points[k].position);
}

// The text is checked by text_error (text_error_test.cpp), its message prefixed.
TEST(WritingLayout, RejectsCharactersOutsideTheAlphabet) {
  EXPECT_EQ(layout_error("AB#C"), "writing: character '#' at index 2 is not in the alphabet (A-Z, a-z, 0-9, space)");
  for (const std::string_view text : {"HI!", "A\nB", "\xC3\xA9", "", "   "}) {
    SCOPED_TRACE(std::string(text));
    const std::string why = text_error(text);
    ASSERT_FALSE(why.empty());
    EXPECT_EQ(layout_error(text), "writing: " + why);
  }
}

TEST(WritingLayout, RejectsBadBoardsAndOptions) {
  EXPECT_NE(layout_error("A", Board{Vec3(0), Vec3(1, 0, 0), Vec3(1, 1, 0)}).find("orthogonal"), std::string::npos);
  EXPECT_NE(layout_error("A", Board{Vec3(0), Vec3(0), Vec3(0, 1, 0)}).find("non-zero"), std::string::npos);
  EXPECT_NE(layout_error("A", Board{Vec3(NAN), Vec3(1, 0, 0), Vec3(0, 1, 0)}).find("finite"), std::string::npos);
  LayoutOptions o;
  o.letter_height = 0.0f;
  EXPECT_NE(layout_error("A", {}, o).find("letter_height"), std::string::npos);
  o = {};
  o.lift = 0.0f;
  EXPECT_NE(layout_error("A", {}, o).find("lift"), std::string::npos);
  o = {};
  o.pen_speed = -1.0f;
  EXPECT_NE(layout_error("A", {}, o).find("pen_speed"), std::string::npos);
  o = {};
  o.travel_speed = INFINITY;
  EXPECT_NE(layout_error("A", {}, o).find("travel_speed"), std::string::npos);
  o = {};
  o.letter_spacing = -0.1f;
  EXPECT_NE(layout_error("A", {}, o).find("letter_spacing"), std::string::npos);
  o = {};
  o.start = Vec3(INFINITY);
  EXPECT_NE(layout_error("A", {}, o).find("start"), std::string::npos);
}

}  // namespace
}  // namespace interpose::writing
