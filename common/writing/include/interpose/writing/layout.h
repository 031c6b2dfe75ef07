#pragma once
// Layout of text on a board: turns a string into a timed hand path, pen down
// along the glyph strokes, pen up (off the board) between them.
//
// Board: a plane through `origin` spanned by the unit, orthogonal `right` and
// `up` vectors (world frame, metres). Text starts at origin (the baseline of
// the first letter, its left edge) and runs along right; letters stand along
// up. The writer is on the side of normal = right x up: pen-up moves leave the
// board by `lift` metres along normal. A glyph point (x, y) in em maps to
// origin + letter_height * ((cursor + x) right + y up).
//
// Path: vertices with times. A segment between two consecutive vertices is
// pen-down exactly when both vertices are on the board (on_board); pen-up
// moves go end of stroke -> lifted by `lift` -> above the next stroke's start
// -> down onto it, so they touch the board only at their ends. The path starts
// lifted above the first stroke (or at options.start, then above the first
// stroke) and ends lifted above the last stroke's end. Times grow from 0:
// pen-down segments at pen_speed, pen-up segments at travel_speed (constant
// speed per segment; m/s).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "interpose/motion/math.h"
#include "interpose/writing/alphabet.h"

namespace interpose::writing {

struct Board {
  motion::Vec3 origin{0.0f};
  motion::Vec3 right{1.0f, 0.0f, 0.0f};
  motion::Vec3 up{0.0f, 1.0f, 0.0f};

  motion::Vec3 normal() const { return glm::normalize(glm::cross(right, up)); }
  // Board whose right / up are the pose's local x / y axes.
  static Board FromPose(const motion::Vec3& position, const motion::Quat& orientation);
};

struct LayoutOptions {
  float letter_height = 0.1f;    // metres, cap height; > 0
  float letter_spacing = 0.2f;   // em between glyphs; >= 0
  float space_width = 0.6f;      // em for ' '; >= 0
  float lift = 0.03f;            // metres along the board normal when the pen is up; > 0
  float pen_speed = 0.15f;       // m/s while writing; > 0
  float travel_speed = 0.3f;     // m/s for pen-up moves; > 0
  std::optional<motion::Vec3> start;  // where the hand is before writing (anywhere in space)
};

struct PathPoint {
  motion::Vec3 position{0.0f};  // world, metres
  double time = 0.0;            // seconds from the start of the path
  bool on_board = false;        // on the board plane (pen touching)
  int character = -1;           // index in the text of the glyph it belongs to; -1 when lifted
};

struct HandPath {
  std::vector<PathPoint> points;  // >= 2
  double duration = 0.0;          // time of the last point
  float width = 0.0f;             // metres along right from origin to the end of the text
};

struct HandSample {
  motion::Vec3 position{0.0f};
  bool pen_down = false;  // on a pen-down segment
};

// The rule for which texts layout_text draws, for anyone who must check a
// text without laying it out (e.g. the server validating a Write): every byte
// is a space or a character find_glyph draws (A-Z, a-z written as the
// capitals, 0-9), and at least one is not a space. Returns "" when the text
// is drawable; otherwise the reason, with no module prefix, naming the first
// offending byte and its 0-based byte index in text:
//   "character '!' at index 5 is not in the alphabet (A-Z, a-z, 0-9, space)"
//   "character byte 0x09 at index 1 is not in the alphabet (...)"
// (quoted when printable ASCII 0x20..0x7E, its hex byte value otherwise, so a
// multi-byte UTF-8 character is named by its first byte), or
//   "the text has nothing to write (empty)" / "... (only spaces)".
// No length limit. Allocates only when it returns a message.
std::string text_error(std::string_view text);

// Fails (nullopt, *error set) when: text_error(text) is not empty (*error is
// "writing: " + that message), the board's right/up are not finite, non-zero
// and orthogonal (|cos| > 1e-4; they are normalized otherwise), or an option
// is out of range. Options and board are checked before the text.
std::optional<HandPath> layout_text(std::string_view text, const Board& board, const LayoutOptions& options,
                                    std::string* error);

// Hand position at time t (clamped to [0, duration]), linear along segments.
// At a vertex shared by a pen-up and a pen-down segment, the later segment's
// state is reported.
HandSample sample_path(const HandPath& path, double t);

// Samples at t = k / rate_hz for k = 0 .. ceil(duration * rate_hz) (the last
// one clamped to the end), e.g. one target per animation frame. rate_hz must
// be finite and > 0 (else empty).
std::vector<HandSample> sample_path_at_rate(const HandPath& path, double rate_hz);

}  // namespace interpose::writing
