#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <unordered_set>

#include "interpose/bvh/raw.h"

namespace interpose::bvh {

std::string_view channel_name(Channel c) {
  switch (c) {
    case Channel::kXposition: return "Xposition";
    case Channel::kYposition: return "Yposition";
    case Channel::kZposition: return "Zposition";
    case Channel::kXrotation: return "Xrotation";
    case Channel::kYrotation: return "Yrotation";
    case Channel::kZrotation: return "Zrotation";
  }
  return "?";
}

std::string ParseError::to_string() const {
  if (line == 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}

namespace {

constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
constexpr bool is_break(char c) { return c == '\n' || c == '\r'; }
constexpr bool is_space(char c) { return is_blank(c) || is_break(c); }

// Thrown only inside this file and turned into ParseError by parse().
struct Failure {
  std::size_t line;
  std::string message;
};

std::string quoted(std::string_view token) {
  if (token.empty()) return "end of file";
  std::string s = "'";
  s.append(token.substr(0, 60));
  if (token.size() > 60) s += "...";
  return s + "'";
}

// Whitespace-separated tokens with line tracking; '{' and '}' are always
// tokens of their own. LF, CRLF and lone CR each end one line.
class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  std::size_t line() const { return line_; }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

  // Next token (empty at end of input); *token_line gets its line.
  std::string_view next(std::size_t* token_line = nullptr) {
    skip_space();
    if (token_line) *token_line = line_;
    if (pos_ >= text_.size()) return {};
    const std::size_t start = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') return text_.substr(pos_++, 1);
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '{' && text_[pos_] != '}') ++pos_;
    return text_.substr(start, pos_ - start);
  }

  std::string_view peek() {
    const std::size_t pos = pos_, line = line_;
    const std::string_view token = next();
    pos_ = pos, line_ = line;
    return token;
  }

  // Frame data: skips blank lines and returns false at end of input;
  // otherwise parses the numbers of one line into out (appended).
  bool read_value_line(std::vector<float>& out, std::size_t* count, std::size_t* value_line) {
    skip_space();
    if (pos_ >= text_.size()) return false;
    *value_line = line_;
    *count = 0;
    const char* const end = text_.data() + text_.size();
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (is_blank(c)) {
        ++pos_;
        continue;
      }
      if (is_break(c)) break;
      const char* first = text_.data() + pos_;
      if (*first == '+') ++first;
      float v = 0.0f;
      auto [ptr, ec] = std::from_chars(first, end, v);
      const bool ends_cleanly = ptr == end || is_space(*ptr);
      if (ec == std::errc::result_out_of_range)
        throw Failure{line_, "value " + quoted(token_at(pos_)) + " is out of float range"};
      if (ec != std::errc() || !ends_cleanly)
        throw Failure{line_, "expected a number, got " + quoted(token_at(pos_))};
      if (!std::isfinite(v)) throw Failure{line_, "value " + quoted(token_at(pos_)) + " is not finite"};
      out.push_back(v);
      ++*count;
      pos_ = static_cast<std::size_t>(ptr - text_.data());
    }
    return true;
  }

 private:
  std::string_view token_at(std::size_t pos) const {
    std::size_t e = pos;
    while (e < text_.size() && !is_space(text_[e])) ++e;
    return text_.substr(pos, e - pos);
  }

  void skip_space() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (is_blank(c)) {
        ++pos_;
      } else if (c == '\n') {
        ++pos_, ++line_;
      } else if (c == '\r') {
        ++pos_, ++line_;
        if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

std::optional<Channel> parse_channel(std::string_view s) {
  static constexpr Channel kAll[] = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                     Channel::kXrotation, Channel::kYrotation, Channel::kZrotation};
  for (Channel c : kAll)
    if (s == channel_name(c)) return c;
  return std::nullopt;
}

class Parser {
 public:
  Parser(std::string_view text, const ParseLimits& limits) : scan_(text), limits_(limits) {}

  RawClip run() {
    RawClip clip;
    std::size_t line = 0;
    std::string_view t = scan_.next(&line);
    if (t != "HIERARCHY") throw Failure{line, "expected 'HIERARCHY' at the start of the file, got " + quoted(t)};
    t = scan_.next(&line);
    if (t != "ROOT") throw Failure{line, "expected 'ROOT' after HIERARCHY, got " + quoted(t)};
    parse_hierarchy(clip, line);

    t = scan_.next(&line);
    if (t.empty()) throw Failure{line, "missing MOTION section after the hierarchy (end of file)"};
    if (t == "}") throw Failure{line, "unbalanced braces: '}' with no open joint"};
    if (t == "ROOT") throw Failure{line, "only one ROOT is supported; found a second ROOT"};
    if (t != "MOTION") throw Failure{line, "expected 'MOTION' after the hierarchy, got " + quoted(t)};
    parse_motion(clip);
    return clip;
  }

 private:
  struct Open {
    int joint;             // -1 for an End Site block
    std::size_t line;      // where it was opened
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
  };

  void expect_open_brace(std::string_view after) {
    std::size_t line = 0;
    const std::string_view t = scan_.next(&line);
    if (t != "{") throw Failure{line, "expected '{' after " + std::string(after) + ", got " + quoted(t)};
  }

  template <typename T = float>
  T read_float(std::string_view what, std::size_t* line_out = nullptr) {
    std::size_t line = 0;
    const std::string_view t = scan_.next(&line);
    if (line_out) *line_out = line;
    std::string_view digits = t;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    T v = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (t.empty() || ec != std::errc() || ptr != digits.data() + digits.size())
      throw Failure{line, "expected a number for " + std::string(what) + ", got " + quoted(t)};
    if (!std::isfinite(v)) throw Failure{line, std::string(what) + " " + quoted(t) + " is not finite"};
    return v;
  }

  motion::Vec3 read_offset() {
    const float x = read_float("OFFSET x");
    const float y = read_float("OFFSET y");
    const float z = read_float("OFFSET z");
    return {x, y, z};
  }

  std::size_t read_count(std::string_view what, std::size_t* line_out = nullptr) {
    std::size_t line = 0;
    const std::string_view t = scan_.next(&line);
    if (line_out) *line_out = line;
    std::size_t v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range)
      throw Failure{line, std::string(what) + " " + quoted(t) + " is too large"};
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size())
      throw Failure{line, "expected a non-negative integer for " + std::string(what) + ", got " + quoted(t)};
    return v;
  }

  void add_joint(RawClip& clip, int parent, std::size_t line, std::vector<Open>& stack) {
    std::size_t name_line = 0;
    const std::string_view name = scan_.next(&name_line);
    const char* keyword = parent < 0 ? "ROOT" : "JOINT";
    if (name.empty() || name == "{" || name == "}")
      throw Failure{name_line, std::string("expected a joint name after ") + keyword + ", got " + quoted(name)};
    if (clip.joints.size() >= limits_.max_joints)
      throw Failure{line, "too many joints (more than " + std::to_string(limits_.max_joints) + ")"};
    if (!names_.insert(std::string(name)).second)
      throw Failure{name_line, "duplicate joint name " + quoted(name)};
    expect_open_brace(std::string(keyword) + " name " + quoted(name));
    RawJoint joint;
    joint.name = std::string(name);
    joint.parent = parent;
    joint.line = line;
    clip.joints.push_back(std::move(joint));
    stack.push_back(Open{static_cast<int>(clip.joints.size() - 1), line});
  }

  void parse_hierarchy(RawClip& clip, std::size_t root_line) {
    std::vector<Open> stack;
    add_joint(clip, -1, root_line, stack);
    while (!stack.empty()) {
      Open& open = stack.back();
      std::size_t line = 0;
      const std::string_view t = scan_.next(&line);
      if (t.empty()) {
        const std::string what =
            open.joint < 0 ? "End Site of joint '" + clip.joints[static_cast<std::size_t>(stack[stack.size() - 2].joint)].name + "'"
                           : "joint '" + clip.joints[static_cast<std::size_t>(open.joint)].name + "'";
        throw Failure{line, "unexpected end of file in the hierarchy: " + what + " opened at line " +
                                std::to_string(open.line) + " is not closed (missing '}')"};
      }
      if (t == "OFFSET") {
        if (open.has_offset) throw Failure{line, "second OFFSET in the same block"};
        if (open.has_children) throw Failure{line, "OFFSET must come before the joint's children"};
        const motion::Vec3 offset = read_offset();
        if (open.joint < 0)
          clip.end_sites.back().offset = offset;
        else
          clip.joints[static_cast<std::size_t>(open.joint)].offset = offset;
        open.has_offset = true;
      } else if (t == "CHANNELS") {
        if (open.joint < 0) throw Failure{line, "an End Site cannot have CHANNELS"};
        if (open.has_channels) throw Failure{line, "second CHANNELS in the same joint"};
        if (open.has_children) throw Failure{line, "CHANNELS must come before the joint's children"};
        parse_channels(clip, clip.joints[static_cast<std::size_t>(open.joint)]);
        open.has_channels = true;
      } else if (t == "JOINT" || t == "End") {
        if (open.joint < 0) throw Failure{line, "an End Site cannot have children, got " + quoted(t)};
        if (!open.has_offset)
          throw Failure{line, "expected OFFSET in joint '" + clip.joints[static_cast<std::size_t>(open.joint)].name +
                                  "' before its children, got " + quoted(t)};
        open.has_children = true;
        const int parent = open.joint;  // `open` may dangle after push_back
        if (t == "JOINT") {
          add_joint(clip, parent, line, stack);
        } else {
          std::size_t site_line = 0;
          const std::string_view site = scan_.next(&site_line);
          if (site != "Site") throw Failure{site_line, "expected 'Site' after 'End', got " + quoted(site)};
          if (clip.end_sites.size() >= limits_.max_joints)
            throw Failure{line, "too many End Sites (more than " + std::to_string(limits_.max_joints) + ")"};
          expect_open_brace("End Site");
          clip.end_sites.push_back(RawEndSite{parent, motion::Vec3(0.0f), line});
          stack.push_back(Open{-1, line});
        }
      } else if (t == "}") {
        if (!open.has_offset) {
          const std::string what = open.joint < 0 ? std::string("End Site")
                                                  : "joint '" + clip.joints[static_cast<std::size_t>(open.joint)].name + "'";
          throw Failure{line, "expected OFFSET in " + what + " opened at line " + std::to_string(open.line) +
                                  ", got '}'"};
        }
        stack.pop_back();
      } else {
        const std::string where = open.joint < 0 ? std::string("an End Site")
                                                 : "joint '" + clip.joints[static_cast<std::size_t>(open.joint)].name + "'";
        throw Failure{line, "expected OFFSET, CHANNELS, JOINT, End Site or '}' in " + where + ", got " + quoted(t)};
      }
    }
  }

  void parse_channels(RawClip& clip, RawJoint& joint) {
    std::size_t count_line = 0;
    const std::size_t count = read_count("the CHANNELS count", &count_line);
    if (count > 6)
      throw Failure{count_line, "CHANNELS count " + std::to_string(count) + " in joint '" + joint.name +
                                    "' is more than 6"};
    joint.first_value = clip.channel_count;
    for (std::size_t k = 0; k < count; ++k) {
      std::size_t line = 0;
      const std::string_view t = scan_.next(&line);
      const std::optional<Channel> c = parse_channel(t);
      if (!c) {
        const bool keyword = t.empty() || t == "JOINT" || t == "End" || t == "}" || t == "OFFSET" || t == "{";
        throw Failure{line, "expected channel name " + std::to_string(k + 1) + " of " + std::to_string(count) +
                                " in joint '" + joint.name + "' (Xposition .. Zrotation), got " + quoted(t) +
                                (keyword ? " (CHANNELS count larger than the names given)" : "")};
      }
      for (Channel prior : joint.channels)
        if (prior == *c)
          throw Failure{line, "duplicate channel " + quoted(t) + " in joint '" + joint.name + "'"};
      joint.channels.push_back(*c);
    }
    if (parse_channel(scan_.peek())) {
      std::size_t line = 0;
      const std::string_view extra = scan_.next(&line);
      throw Failure{line, "joint '" + joint.name + "' declares CHANNELS " + std::to_string(count) +
                              " but lists more names: " + quoted(extra)};
    }
    clip.channel_count += count;
  }

  // "Frames:" or "Frames :" (and "Frame Time:" likewise).
  void expect_keyword_colon(std::string_view first, std::string_view second_or_empty, std::string_view what) {
    std::size_t line = 0;
    std::string_view t = scan_.next(&line);
    std::string_view want_last = second_or_empty.empty() ? first : second_or_empty;
    if (!second_or_empty.empty()) {
      if (t != first) throw Failure{line, "expected '" + std::string(what) + "' after MOTION, got " + quoted(t)};
      t = scan_.next(&line);
    }
    const std::string with_colon = std::string(want_last) + ":";
    if (t == with_colon) return;
    if (t == want_last) {
      const std::string_view colon = scan_.next(&line);
      if (colon == ":") return;
      throw Failure{line, "expected ':' after '" + std::string(what) + "', got " + quoted(colon)};
    }
    throw Failure{line, "expected '" + std::string(what) + "' after MOTION, got " + quoted(t)};
  }

  void parse_motion(RawClip& clip) {
    expect_keyword_colon("Frames", "", "Frames:");
    std::size_t frames_line = 0;
    const std::size_t frames = read_count("Frames", &frames_line);
    expect_keyword_colon("Frame", "Time", "Frame Time:");
    std::size_t time_line = 0;
    const double frame_time = read_float<double>("Frame Time", &time_line);
    if (!(frame_time > 0.0)) throw Failure{time_line, "Frame Time must be > 0, got " + std::to_string(frame_time)};
    clip.frame_time = frame_time;
    clip.frame_count = frames;

    if (clip.channel_count > 0 && frames > limits_.max_values / clip.channel_count)
      throw Failure{frames_line, "Frames " + std::to_string(frames) + " x " + std::to_string(clip.channel_count) +
                                     " channels exceeds the limit of " + std::to_string(limits_.max_values) +
                                     " values"};
    if (clip.channel_count == 0) {
      if (!scan_.at_end()) {
        std::size_t line = 0;
        const std::string_view t = scan_.next(&line);
        throw Failure{line, "the hierarchy has no channels, so no frame values are expected, got " + quoted(t)};
      }
      return;
    }
    clip.values.reserve(frames * clip.channel_count);
    std::size_t count = 0, line = 0;
    for (std::size_t f = 0; f < frames; ++f) {
      if (!scan_.read_value_line(clip.values, &count, &line))
        throw Failure{scan_.line(), "end of file after " + std::to_string(f) + " frames, but Frames says " +
                                        std::to_string(frames)};
      if (count != clip.channel_count)
        throw Failure{line, "frame " + std::to_string(f) + " has " + std::to_string(count) + " values, expected " +
                                std::to_string(clip.channel_count) + " (one per channel)"};
    }
    if (scan_.read_value_line(clip.values, &count, &line))
      throw Failure{line, "more frame lines than Frames says (" + std::to_string(frames) + ")"};
  }

  Scanner scan_;
  ParseLimits limits_;
  std::unordered_set<std::string> names_;
};

}  // namespace

std::optional<RawClip> parse(std::string_view text, std::string_view source_name, ParseError* error,
                             const ParseLimits& limits) {
  // A UTF-8 byte order mark (some Windows exporters write one) is not content.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  try {
    Parser parser(text, limits);
    RawClip clip = parser.run();
    clip.source = std::string(source_name);
    return clip;
  } catch (const Failure& f) {
    if (error) *error = ParseError{std::string(source_name), f.line, f.message};
    return std::nullopt;
  }
}

std::optional<RawClip> load(const std::filesystem::path& path, ParseError* error, const ParseLimits& limits) {
  const std::string name = path.filename().string();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = ParseError{path.string(), 0, "cannot open the file"};
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) {
    if (error) *error = ParseError{path.string(), 0, "cannot determine the file size"};
    return std::nullopt;
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (in.gcount() != size) {
    if (error) *error = ParseError{path.string(), 0, "read error"};
    return std::nullopt;
  }
  return parse(text, name, error, limits);
}

}  // namespace interpose::bvh
