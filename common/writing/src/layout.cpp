#include "interpose/writing/layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace interpose::writing {

Board Board::FromPose(const motion::Vec3& position, const motion::Quat& orientation) {
  return Board{position, orientation * motion::Vec3(1, 0, 0), orientation * motion::Vec3(0, 1, 0)};
}

namespace {

bool positive(float v) { return std::isfinite(v) && v > 0.0f; }
bool non_negative(float v) { return std::isfinite(v) && v >= 0.0f; }

class PathBuilder {
 public:
  PathBuilder(const LayoutOptions& options, motion::Vec3 lift) : options_(options), lift_(lift) {}

  void move(const motion::Vec3& p, bool on_board, int character) {
    if (!path_.points.empty()) {
      const PathPoint& last = path_.points.back();
      const float d = glm::length(p - last.position);
      if (d <= 1e-9f) return;
      const bool pen_down = last.on_board && on_board;
      time_ += d / (pen_down ? options_.pen_speed : options_.travel_speed);
    }
    path_.points.push_back(PathPoint{p, time_, on_board, on_board ? character : -1});
  }

  // Pen-up from wherever the hand is to `target` on the board, then down.
  void travel_to(const motion::Vec3& target, int character) {
    if (!path_.points.empty() && path_.points.back().on_board) move(path_.points.back().position + lift_, false, -1);
    move(target + lift_, false, -1);
    move(target, true, character);
  }

  HandPath finish(float width) {
    if (!path_.points.empty() && path_.points.back().on_board) move(path_.points.back().position + lift_, false, -1);
    path_.duration = time_;
    path_.width = width;
    return std::move(path_);
  }

 private:
  const LayoutOptions& options_;
  motion::Vec3 lift_;
  HandPath path_;
  double time_ = 0.0;
};

}  // namespace

std::string text_error(std::string_view text) {
  bool anything = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ') continue;
    if (find_glyph(c) != nullptr) {
      anything = true;
      continue;
    }
    const auto byte = static_cast<unsigned char>(c);
    char named[16];
    if (byte >= 0x20 && byte < 0x7f)
      std::snprintf(named, sizeof named, "'%c'", c);
    else
      std::snprintf(named, sizeof named, "byte 0x%02X", byte);
    return "character " + std::string(named) + " at index " + std::to_string(i) +
           " is not in the alphabet (A-Z, a-z, 0-9, space)";
  }
  if (text.empty()) return "the text has nothing to write (empty)";
  if (!anything) return "the text has nothing to write (only spaces)";
  return {};
}

std::optional<HandPath> layout_text(std::string_view text, const Board& board, const LayoutOptions& options,
                                    std::string* error) {
  auto fail = [&](std::string why) -> std::optional<HandPath> {
    if (error) *error = "writing: " + std::move(why);
    return std::nullopt;
  };
  if (!positive(options.letter_height)) return fail("letter_height must be finite and > 0");
  if (!non_negative(options.letter_spacing)) return fail("letter_spacing must be finite and >= 0");
  if (!non_negative(options.space_width)) return fail("space_width must be finite and >= 0");
  if (!positive(options.lift)) return fail("lift must be finite and > 0");
  if (!positive(options.pen_speed)) return fail("pen_speed must be finite and > 0");
  if (!positive(options.travel_speed)) return fail("travel_speed must be finite and > 0");
  if (options.start && !motion::is_finite(*options.start)) return fail("start must be finite");
  if (!motion::is_finite(board.origin) || !motion::is_finite(board.right) || !motion::is_finite(board.up))
    return fail("board origin, right and up must be finite");
  const float right_length = glm::length(board.right), up_length = glm::length(board.up);
  if (!(right_length > 1e-6f) || !(up_length > 1e-6f)) return fail("board right and up must be non-zero");
  const motion::Vec3 right = board.right / right_length, up = board.up / up_length;
  if (std::fabs(glm::dot(right, up)) > 1e-4f)
    return fail("board right and up must be orthogonal (cos = " + std::to_string(glm::dot(right, up)) + ")");
  const motion::Vec3 normal = glm::normalize(glm::cross(right, up));

  // Validate every character before building anything.
  if (std::string why = text_error(text); !why.empty()) return fail(std::move(why));

  const float h = options.letter_height;
  auto on_board = [&](float x_em, float y_em) { return board.origin + h * (x_em * right + y_em * up); };
  PathBuilder builder(options, options.lift * normal);
  if (options.start) builder.move(*options.start, false, -1);
  float cursor = 0.0f;  // em
  float end_of_text = 0.0f;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == ' ') {
      cursor += options.space_width;
      continue;
    }
    const Glyph& glyph = *find_glyph(text[i]);
    for (const Stroke& stroke : glyph.strokes) {
      builder.travel_to(on_board(cursor + stroke.points[0].x, stroke.points[0].y), static_cast<int>(i));
      for (std::size_t k = 1; k < stroke.points.size(); ++k)
        builder.move(on_board(cursor + stroke.points[k].x, stroke.points[k].y), true, static_cast<int>(i));
    }
    end_of_text = cursor + glyph.advance;
    cursor = end_of_text + options.letter_spacing;
  }
  return builder.finish(end_of_text * h);
}

HandSample sample_path(const HandPath& path, double t) {
  if (path.points.empty()) return {};
  if (!(t > path.points.front().time)) return {path.points.front().position, false};
  if (t >= path.duration) return {path.points.back().position, false};
  const auto next = std::upper_bound(path.points.begin(), path.points.end(), t,
                                     [](double value, const PathPoint& p) { return value < p.time; });
  const PathPoint& b = *next;
  const PathPoint& a = *(next - 1);
  const double span = b.time - a.time;
  const float u = span > 0.0 ? static_cast<float>((t - a.time) / span) : 1.0f;
  return {motion::lerp(a.position, b.position, u), a.on_board && b.on_board};
}

std::vector<HandSample> sample_path_at_rate(const HandPath& path, double rate_hz) {
  std::vector<HandSample> samples;
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz) || path.points.empty()) return samples;
  const auto count = static_cast<std::size_t>(std::ceil(path.duration * rate_hz - 1e-9)) + 1;
  samples.reserve(count);
  for (std::size_t k = 0; k < count; ++k) samples.push_back(sample_path(path, std::min(path.duration, k / rate_hz)));
  return samples;
}

}  // namespace interpose::writing
