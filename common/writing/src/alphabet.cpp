#include "interpose/writing/alphabet.h"

#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <initializer_list>

namespace interpose::writing {

namespace {

// Stroke builder: straight runs and elliptic arcs appended to one polyline.
class Pen {
 public:
  Pen& to(float x, float y) {
    const Point2 p(x, y);
    if (points_.empty() || glm::length(points_.back() - p) > 1e-6f) points_.push_back(p);
    return *this;
  }
  // Arc of the ellipse centred (cx, cy) with radii (rx, ry), from angle a0 to
  // a1 in degrees (counter-clockwise when a1 > a0), about 12 degrees a step.
  Pen& arc(float cx, float cy, float rx, float ry, float a0, float a1) {
    const int steps = std::max(4, static_cast<int>(std::ceil(std::fabs(a1 - a0) / 12.0f)));
    for (int k = 0; k <= steps; ++k) {
      const float a = glm::radians(a0 + (a1 - a0) * static_cast<float>(k) / static_cast<float>(steps));
      to(cx + rx * std::cos(a), cy + ry * std::sin(a));
    }
    return *this;
  }
  Stroke done() { return Stroke{std::move(points_)}; }

 private:
  std::vector<Point2> points_;
};

Stroke line(std::initializer_list<Point2> points) {
  Pen pen;
  for (const Point2& p : points) pen.to(p.x, p.y);
  return pen.done();
}

std::vector<Glyph> build_alphabet() {
  std::vector<Glyph> g;
  auto add = [&](char c, float advance, std::vector<Stroke> strokes) { g.push_back(Glyph{c, advance, std::move(strokes)}); };

  add('A', 0.7f, {line({{0, 0}, {0.35f, 1}, {0.7f, 0}}), line({{0.14f, 0.4f}, {0.56f, 0.4f}})});
  add('B', 0.6f, {line({{0, 0}, {0, 1}}),
                  Pen().to(0, 1).to(0.35f, 1).arc(0.35f, 0.75f, 0.22f, 0.25f, 90, -90).to(0, 0.5f).done(),
                  Pen().to(0, 0.5f).to(0.35f, 0.5f).arc(0.35f, 0.25f, 0.25f, 0.25f, 90, -90).to(0, 0).done()});
  add('C', 0.65f, {Pen().arc(0.35f, 0.5f, 0.33f, 0.5f, 45, 315).done()});
  add('D', 0.65f, {line({{0, 0}, {0, 1}}),
                   Pen().to(0, 1).to(0.2f, 1).arc(0.2f, 0.5f, 0.45f, 0.5f, 90, -90).to(0, 0).done()});
  add('E', 0.55f, {line({{0.55f, 1}, {0, 1}, {0, 0}, {0.55f, 0}}), line({{0, 0.5f}, {0.45f, 0.5f}})});
  add('F', 0.55f, {line({{0.55f, 1}, {0, 1}, {0, 0}}), line({{0, 0.5f}, {0.45f, 0.5f}})});
  add('G', 0.7f, {Pen().arc(0.35f, 0.5f, 0.35f, 0.5f, 45, 360).to(0.4f, 0.5f).done()});
  add('H', 0.6f, {line({{0, 1}, {0, 0}}), line({{0.6f, 1}, {0.6f, 0}}), line({{0, 0.5f}, {0.6f, 0.5f}})});
  add('I', 0.3f, {line({{0.15f, 1}, {0.15f, 0}}), line({{0, 1}, {0.3f, 1}}), line({{0, 0}, {0.3f, 0}})});
  add('J', 0.5f, {Pen().to(0.5f, 1).to(0.5f, 0.25f).arc(0.25f, 0.25f, 0.25f, 0.25f, 0, -180).done()});
  add('K', 0.6f, {line({{0, 1}, {0, 0}}), line({{0.6f, 1}, {0, 0.4f}}), line({{0.2f, 0.6f}, {0.6f, 0}})});
  add('L', 0.5f, {line({{0, 1}, {0, 0}, {0.5f, 0}})});
  add('M', 0.8f, {line({{0, 0}, {0, 1}, {0.4f, 0.4f}, {0.8f, 1}, {0.8f, 0}})});
  add('N', 0.65f, {line({{0, 0}, {0, 1}, {0.65f, 0}, {0.65f, 1}})});
  add('O', 0.7f, {Pen().arc(0.35f, 0.5f, 0.35f, 0.5f, 90, 450).done()});
  add('P', 0.6f, {line({{0, 0}, {0, 1}}),
                  Pen().to(0, 1).to(0.33f, 1).arc(0.33f, 0.75f, 0.25f, 0.25f, 90, -90).to(0, 0.5f).done()});
  add('Q', 0.7f, {Pen().arc(0.35f, 0.5f, 0.35f, 0.5f, 90, 450).done(), line({{0.42f, 0.25f}, {0.7f, 0}})});
  add('R', 0.6f, {line({{0, 0}, {0, 1}}),
                  Pen().to(0, 1).to(0.33f, 1).arc(0.33f, 0.75f, 0.25f, 0.25f, 90, -90).to(0, 0.5f).done(),
                  line({{0.28f, 0.5f}, {0.6f, 0}})});
  add('S', 0.6f, {Pen().arc(0.3f, 0.75f, 0.28f, 0.25f, 20, 270).arc(0.3f, 0.25f, 0.3f, 0.25f, 90, -160).done()});
  add('T', 0.6f, {line({{0, 1}, {0.6f, 1}}), line({{0.3f, 1}, {0.3f, 0}})});
  add('U', 0.6f, {Pen().to(0, 1).to(0, 0.3f).arc(0.3f, 0.3f, 0.3f, 0.3f, 180, 360).to(0.6f, 1).done()});
  add('V', 0.7f, {line({{0, 1}, {0.35f, 0}, {0.7f, 1}})});
  add('W', 0.9f, {line({{0, 1}, {0.2f, 0}, {0.45f, 0.7f}, {0.7f, 0}, {0.9f, 1}})});
  add('X', 0.6f, {line({{0, 1}, {0.6f, 0}}), line({{0.6f, 1}, {0, 0}})});
  add('Y', 0.6f, {line({{0, 1}, {0.3f, 0.5f}, {0.6f, 1}}), line({{0.3f, 0.5f}, {0.3f, 0}})});
  add('Z', 0.6f, {line({{0, 1}, {0.6f, 1}, {0, 0}, {0.6f, 0}})});

  add('0', 0.6f, {Pen().arc(0.3f, 0.5f, 0.3f, 0.5f, 90, 450).done(), line({{0.12f, 0.2f}, {0.48f, 0.8f}})});
  add('1', 0.4f, {line({{0.05f, 0.8f}, {0.25f, 1}, {0.25f, 0}})});
  add('2', 0.6f, {Pen().arc(0.3f, 0.7f, 0.3f, 0.3f, 160, -20).to(0, 0).to(0.6f, 0).done()});
  add('3', 0.6f, {Pen().arc(0.3f, 0.75f, 0.27f, 0.25f, 150, -90).arc(0.3f, 0.25f, 0.3f, 0.25f, 90, -150).done()});
  add('4', 0.6f, {line({{0.45f, 0}, {0.45f, 1}, {0, 0.3f}, {0.6f, 0.3f}})});
  add('5', 0.6f, {Pen().to(0.55f, 1).to(0.08f, 1).to(0.05f, 0.55f).arc(0.3f, 0.3f, 0.3f, 0.3f, 130, -150).done()});
  add('6', 0.6f, {Pen().to(0.5f, 1).to(0.2f, 0.75f).to(0.02f, 0.35f).arc(0.3f, 0.3f, 0.3f, 0.3f, 180, 540).done()});
  add('7', 0.6f, {line({{0, 1}, {0.6f, 1}, {0.2f, 0}})});
  add('8', 0.6f, {Pen().arc(0.3f, 0.75f, 0.25f, 0.25f, 270, 630).done(), Pen().arc(0.3f, 0.25f, 0.3f, 0.25f, 90, 450).done()});
  add('9', 0.6f, {Pen().arc(0.3f, 0.7f, 0.3f, 0.3f, 0, 360).to(0.45f, 0).done()});
  return g;
}

const std::vector<Glyph>& alphabet() {
  static const std::vector<Glyph> glyphs = build_alphabet();
  return glyphs;
}

}  // namespace

std::string_view drawn_characters() { return "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"; }

const Glyph* find_glyph(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : alphabet())
    if (g.character == c) return &g;
  return nullptr;
}

}  // namespace interpose::writing
