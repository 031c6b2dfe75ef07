#pragma once
// The built-in stroke alphabet: capitals A-Z and digits 0-9 drawn as pen
// strokes (polylines), in the order and direction a hand would write them.
//
// Glyph coordinates are in a unit em box: x from 0 (left) to advance (the
// glyph's own width, 0.3 .. 0.9), y from 0 (baseline) to 1 (cap height).
// Every point of every stroke lies in [0, advance] x [0, 1]. Lower-case a-z
// are accepted and written as the capitals; a space has no glyph (layout.h
// gives it a width). Nothing else is in the alphabet.

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

namespace interpose::writing {

using Point2 = glm::vec2;  // em units

struct Stroke {
  std::vector<Point2> points;  // >= 2 points, consecutive points distinct
};

struct Glyph {
  char character = 0;  // the capital or digit
  float advance = 0;   // width in em (> 0)
  std::vector<Stroke> strokes;  // >= 1
};

// Every character the alphabet draws: "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789".
std::string_view drawn_characters();

// The glyph of c (a lower-case letter maps to its capital), or nullptr when c
// is not in the alphabet (space included: it has no strokes).
const Glyph* find_glyph(char c);

}  // namespace interpose::writing
