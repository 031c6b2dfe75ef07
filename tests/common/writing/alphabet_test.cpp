// The stroke alphabet: coverage of what it claims, glyph geometry, and
// rejection of everything else.
#include <gtest/gtest.h>

#include <set>

#include "interpose/writing/alphabet.h"
#include "interpose_test_helpers.h"

namespace interpose::writing {
namespace {

TEST(WritingAlphabet, EveryClaimedCharacterHasRealStrokes) {
  const std::string_view claimed = drawn_characters();
  EXPECT_EQ(claimed.size(), 36u);
  for (char c : claimed) {
    SCOPED_TRACE(std::string(1, c));
    const Glyph* g = find_glyph(c);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->character, c);
    EXPECT_GT(g->advance, 0.25f);
    EXPECT_LE(g->advance, 1.0f);
    ASSERT_FALSE(g->strokes.empty());
    float ink = 0.0f, lowest = 1.0f, highest = 0.0f;
    for (const Stroke& s : g->strokes) {
      ASSERT_GE(s.points.size(), 2u);
      for (std::size_t k = 0; k < s.points.size(); ++k) {
        const Point2 p = s.points[k];
        EXPECT_GE(p.x, -1e-5f);
        EXPECT_LE(p.x, g->advance + 1e-5f);
        EXPECT_GE(p.y, -1e-5f);
        EXPECT_LE(p.y, 1.0f + 1e-5f);
        lowest = std::min(lowest, p.y), highest = std::max(highest, p.y);
        if (k > 0) {
          const float d = glm::length(p - s.points[k - 1]);
          EXPECT_GT(d, 1e-6f);
          ink += d;
        }
      }
    }
    // Every glyph spans (nearly) the cap height and has a real amount of ink.
    EXPECT_LT(lowest, 0.05f);
    EXPECT_GT(highest, 0.95f);
    EXPECT_GT(ink, 1.0f);
  }
}

TEST(WritingAlphabet, GlyphsAreDistinct) {
  // No two glyphs share the same stroke geometry (e.g. O and 0, I and 1).
  std::set<std::vector<float>> shapes;
  for (char c : drawn_characters()) {
    std::vector<float> key;
    for (const Stroke& s : find_glyph(c)->strokes)
      for (const Point2& p : s.points) key.push_back(p.x), key.push_back(p.y);
    EXPECT_TRUE(shapes.insert(key).second) << c;
  }
}

TEST(WritingAlphabet, LowerCaseIsWrittenAsCapitals) {
  for (char c = 'a'; c <= 'z'; ++c) {
    const Glyph* g = find_glyph(c);
    ASSERT_NE(g, nullptr) << c;
    EXPECT_EQ(g, find_glyph(static_cast<char>(c - 'a' + 'A')));
  }
}

TEST(WritingAlphabet, EverythingElseIsRejected) {
  int accepted = 0;
  for (int v = 0; v < 256; ++v) {
    const char c = static_cast<char>(v);
    const bool claimed = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
    EXPECT_EQ(find_glyph(c) != nullptr, claimed) << "byte " << v;
    accepted += find_glyph(c) != nullptr;
  }
  EXPECT_EQ(accepted, 26 + 26 + 10);
  EXPECT_EQ(find_glyph(' '), nullptr);
}

}  // namespace
}  // namespace interpose::writing
