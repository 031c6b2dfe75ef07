// BVH parser: accepted syntax variants and one test per error case.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "interpose/bvh/raw.h"
#include "interpose_test_helpers.h"

namespace interpose::bvh {
namespace {

// Two joints and an End Site; root 6 channels, child 3, two frames.
const char* const kSmall =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Chest\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0333333\n"
    "1 2 3 0 0 0 0 0 0\n"
    "4 5 6 10 20 30 -1 -2 -3\n";

std::optional<RawClip> parse_string(const std::string& text, ParseError* error) {
  return parse(text, "test.bvh", error);
}

// Asserts that parsing fails at `line` with a message containing `fragment`.
void expect_error(const std::string& text, std::size_t line, const std::string& fragment,
                  const ParseLimits& limits = {}) {
  ParseError error;
  const std::optional<RawClip> clip = parse(text, "walk.bvh", &error, limits);
  ASSERT_FALSE(clip.has_value()) << "parsed although it should fail with: " << fragment;
  EXPECT_EQ(error.file, "walk.bvh");
  EXPECT_EQ(error.line, line) << error.to_string();
  EXPECT_NE(error.message.find(fragment), std::string::npos) << error.to_string();
  EXPECT_EQ(error.to_string().rfind("walk.bvh:" + std::to_string(line) + ": ", 0), 0u) << error.to_string();
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(BvhParse, ReadsHierarchyChannelsAndFrames) {
  ParseError error;
  const auto clip = parse_string(kSmall, &error);
  ASSERT_TRUE(clip) << error.to_string();
  EXPECT_EQ(clip->source, "test.bvh");
  ASSERT_EQ(clip->joints.size(), 2u);
  EXPECT_EQ(clip->joints[0].name, "Hips");
  EXPECT_EQ(clip->joints[0].parent, -1);
  EXPECT_EQ(clip->joints[1].name, "Chest");
  EXPECT_EQ(clip->joints[1].parent, 0);
  EXPECT_EQ(clip->joints[1].line, 6u);
  EXPECT_EQ(clip->joints[1].offset, motion::Vec3(0, 10, 0));
  ASSERT_EQ(clip->joints[0].channels.size(), 6u);
  EXPECT_EQ(clip->joints[0].channels[3], Channel::kZrotation);
  EXPECT_EQ(clip->joints[0].channels[4], Channel::kXrotation);
  EXPECT_EQ(clip->joints[1].first_value, 6u);
  ASSERT_EQ(clip->end_sites.size(), 1u);
  EXPECT_EQ(clip->end_sites[0].joint, 1);
  EXPECT_EQ(clip->end_sites[0].offset, motion::Vec3(0, 5, 0));
  EXPECT_EQ(clip->channel_count, 9u);
  EXPECT_EQ(clip->frame_count, 2u);
  EXPECT_DOUBLE_EQ(clip->frame_time, 0.0333333);
  ASSERT_EQ(clip->values.size(), 18u);
  EXPECT_EQ(clip->value(1, 0, 2), 6.0f);
  EXPECT_EQ(clip->value(1, 1, 0), -1.0f);
  EXPECT_EQ(clip->frame(1)[5], 30.0f);
}

TEST(BvhParse, LineEndingsAndWhitespaceDoNotMatter) {
  const auto reference = parse_string(kSmall, nullptr);
  ASSERT_TRUE(reference);
  std::string crlf, cr, mixed, messy;
  int n = 0;
  for (const char c : std::string(kSmall)) {
    if (c == '\n') {
      crlf += "\r\n";
      cr += "\r";
      mixed += (n++ % 2) ? "\r\n" : "\n";
      messy += " \t \n\n  \t";
    } else if (c == ' ') {
      crlf += c, cr += c, mixed += c;
      messy += "\t  ";
    } else {
      crlf += c, cr += c, mixed += c, messy += c;
    }
  }
  std::string bom = "\xEF\xBB\xBF" + std::string(kSmall);
  for (const std::string* text : {&crlf, &cr, &mixed, &messy, &bom}) {
    ParseError error;
    const auto clip = parse_string(*text, &error);
    ASSERT_TRUE(clip) << error.to_string();
    EXPECT_EQ(clip->values, reference->values);
    EXPECT_EQ(clip->joints.size(), reference->joints.size());
    EXPECT_EQ(clip->joints[1].channels, reference->joints[1].channels);
  }
  // Line numbers still count CRLF as one line break, lone CR too.
  ParseError error;
  EXPECT_FALSE(parse_string(replace(crlf, "CHANNELS 3", "CHANNELS x"), &error));
  EXPECT_EQ(error.line, 9u);
  EXPECT_FALSE(parse_string(replace(cr, "CHANNELS 3", "CHANNELS x"), &error));
  EXPECT_EQ(error.line, 9u);
}

TEST(BvhParse, AnyChannelSubsetAndOrder) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\nOFFSET 1 2 3\nCHANNELS 4 Yrotation Zposition Xrotation Xposition\n"
      "JOINT a\n{\nOFFSET 0 1 0\nCHANNELS 0\nJOINT b\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nJOINT c\n{\nOFFSET 1 0 0\n}\n}\n"
      "MOTION\nFrames : 1\nFrame Time : +.5\n+1 2e1 -3.5E-1 4. 5\n";
  ParseError error;
  const auto clip = parse_string(text, &error);
  ASSERT_TRUE(clip) << error.to_string();
  ASSERT_EQ(clip->joints.size(), 4u);
  EXPECT_EQ(clip->joints[0].channels,
            (std::vector<Channel>{Channel::kYrotation, Channel::kZposition, Channel::kXrotation, Channel::kXposition}));
  EXPECT_TRUE(clip->joints[1].channels.empty());
  EXPECT_EQ(clip->joints[2].parent, 1);
  EXPECT_EQ(clip->joints[2].first_value, 4u);
  EXPECT_EQ(clip->joints[3].parent, 0);
  EXPECT_TRUE(clip->joints[3].channels.empty());  // no CHANNELS line at all
  EXPECT_EQ(clip->channel_count, 5u);
  EXPECT_DOUBLE_EQ(clip->frame_time, 0.5);
  EXPECT_EQ(clip->values, (std::vector<float>{1.0f, 20.0f, -0.35f, 4.0f, 5.0f}));
}

TEST(BvhParse, ZeroFramesIsAValidClip) {
  const std::string text = replace(replace(kSmall, "Frames: 2", "Frames: 0"), "1 2 3 0 0 0 0 0 0\n4 5 6 10 20 30 -1 -2 -3\n", "");
  ParseError error;
  const auto clip = parse_string(text, &error);
  ASSERT_TRUE(clip) << error.to_string();
  EXPECT_EQ(clip->frame_count, 0u);
  EXPECT_TRUE(clip->values.empty());
}

TEST(BvhParse, LoadsFromFileAndNamesIt) {
  const auto dir = std::filesystem::temp_directory_path() / "interpose_bvh_parse_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "small.bvh";
  {
    std::ofstream(path, std::ios::binary) << replace(kSmall, "MOTION", "MOTON");
  }
  ParseError error;
  EXPECT_FALSE(load(path, &error));
  EXPECT_EQ(error.to_string(), "small.bvh:16: expected 'MOTION' after the hierarchy, got 'MOTON'");
  {
    std::ofstream(path, std::ios::binary) << kSmall;
  }
  const auto clip = load(path, &error);
  ASSERT_TRUE(clip) << error.to_string();
  EXPECT_EQ(clip->source, "small.bvh");
  EXPECT_FALSE(load(dir / "missing.bvh", &error));
  EXPECT_NE(error.to_string().find("cannot open"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// ---- error cases: file name, line, what was expected ----

TEST(BvhParseErrors, NotABvhFile) {
  expect_error("", 1, "expected 'HIERARCHY'");
  expect_error("\n\nHIERACHY\nROOT a\n", 3, "expected 'HIERARCHY' at the start of the file, got 'HIERACHY'");
  expect_error("HIERARCHY\nJOINT a\n", 2, "expected 'ROOT' after HIERARCHY, got 'JOINT'");
}

TEST(BvhParseErrors, JointWithoutBrace) {
  expect_error(replace(kSmall, "  JOINT Chest\n  {\n", "  JOINT Chest\n"), 7,
               "expected '{' after JOINT name 'Chest', got 'OFFSET'");
  expect_error(replace(kSmall, "ROOT Hips\n{\n", "ROOT Hips\n"), 3, "expected '{' after ROOT name 'Hips'");
  expect_error(replace(kSmall, "  JOINT Chest\n", "  JOINT\n"), 7, "expected a joint name after JOINT, got '{'");
}

TEST(BvhParseErrors, TruncatedHierarchy) {
  const std::string text = kSmall;
  expect_error(text.substr(0, text.find("    End Site")), 10,
               "unexpected end of file in the hierarchy: joint 'Chest' opened at line 6 is not closed");
  expect_error(text.substr(0, text.find("    }\n  }")), 13, "End Site of joint 'Chest' opened at line 10");
  expect_error(text.substr(0, text.find("OFFSET 0 10 0") + 10), 8, "expected a number for OFFSET z, got end of file");
}

TEST(BvhParseErrors, UnbalancedBraces) {
  expect_error(replace(kSmall, "}\nMOTION", "}\n}\nMOTION"), 16, "unbalanced braces: '}' with no open joint");
  // One '}' missing: MOTION is read inside the root joint.
  expect_error(replace(kSmall, "  }\n}\nMOTION", "  }\nMOTION"), 15,
               "expected OFFSET, CHANNELS, JOINT, End Site or '}' in joint 'Hips', got 'MOTION'");
  expect_error(replace(kSmall, "    {\n      OFFSET 0 5 0", "      OFFSET 0 5 0"), 11, "expected '{' after End Site");
}

TEST(BvhParseErrors, MissingMotion) {
  const std::string text = kSmall;
  expect_error(text.substr(0, text.find("MOTION")), 16, "missing MOTION section");
  expect_error(replace(kSmall, "MOTION\n", ""), 16, "expected 'MOTION' after the hierarchy, got 'Frames:'");
  expect_error(replace(kSmall, "MOTION\n", "ROOT Other\n"), 16, "only one ROOT is supported");
}

TEST(BvhParseErrors, MissingFramesOrFrameTime) {
  expect_error(replace(kSmall, "Frames: 2", "Frame: 2"), 17, "expected 'Frames:' after MOTION, got 'Frame:'");
  expect_error(replace(kSmall, "Frames: 2", "Frames 2"), 17, "expected ':' after 'Frames:', got '2'");
  expect_error(replace(kSmall, "Frames: 2", "Frames: two"), 17, "expected a non-negative integer for Frames, got 'two'");
  expect_error(replace(kSmall, "Frames: 2", "Frames: -2"), 17, "expected a non-negative integer for Frames");
  expect_error(replace(kSmall, "Frame Time: 0.0333333", "Frame Tme: 0.0333333"), 18, "expected 'Frame Time:'");
  expect_error(replace(kSmall, "Frame Time: 0.0333333", "Frame Time: x"), 18, "expected a number for Frame Time, got 'x'");
}

TEST(BvhParseErrors, BadFrameTime) {
  expect_error(replace(kSmall, "0.0333333", "0"), 18, "Frame Time must be > 0");
  expect_error(replace(kSmall, "0.0333333", "-0.01"), 18, "Frame Time must be > 0");
  expect_error(replace(kSmall, "0.0333333", "nan"), 18, "Frame Time 'nan' is not finite");
  expect_error(replace(kSmall, "0.0333333", "inf"), 18, "Frame Time 'inf' is not finite");
}

TEST(BvhParseErrors, TooFewValuesInAFrame) {
  expect_error(replace(kSmall, "4 5 6 10 20 30 -1 -2 -3", "4 5 6 10 20 30 -1 -2"), 20,
               "frame 1 has 8 values, expected 9 (one per channel)");
}

TEST(BvhParseErrors, TooManyValuesInAFrame) {
  expect_error(replace(kSmall, "1 2 3 0 0 0 0 0 0", "1 2 3 0 0 0 0 0 0 7"), 19, "frame 0 has 10 values, expected 9");
}

TEST(BvhParseErrors, FewerFramesThanDeclared) {
  expect_error(replace(kSmall, "Frames: 2", "Frames: 3"), 21, "end of file after 2 frames, but Frames says 3");
}

TEST(BvhParseErrors, MoreFramesThanDeclared) {
  expect_error(replace(kSmall, "Frames: 2", "Frames: 1"), 20, "more frame lines than Frames says (1)");
}

TEST(BvhParseErrors, NonNumericValue) {
  expect_error(replace(kSmall, "10 20 30", "10 abc 30"), 20, "expected a number, got 'abc'");
  expect_error(replace(kSmall, "10 20 30", "10 2.0x 30"), 20, "expected a number, got '2.0x'");
  expect_error(replace(kSmall, "10 20 30", "10 1.#QNAN 30"), 20, "expected a number, got '1.#QNAN'");
  expect_error(replace(kSmall, "OFFSET 0 10 0", "OFFSET 0 ten 0"), 8, "expected a number for OFFSET y, got 'ten'");
}

TEST(BvhParseErrors, NonFiniteValue) {
  expect_error(replace(kSmall, "10 20 30", "10 nan 30"), 20, "value 'nan' is not finite");
  expect_error(replace(kSmall, "10 20 30", "10 -inf 30"), 20, "value '-inf' is not finite");
  expect_error(replace(kSmall, "10 20 30", "10 1e999 30"), 20, "value '1e999' is out of float range");
  expect_error(replace(kSmall, "OFFSET 0 10 0", "OFFSET 0 inf 0"), 8, "OFFSET y 'inf' is not finite");
}

TEST(BvhParseErrors, BadChannelName) {
  expect_error(replace(kSmall, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotaton Yrotation"),
               9, "expected channel name 2 of 3 in joint 'Chest' (Xposition .. Zrotation), got 'Xrotaton'");
  expect_error(replace(kSmall, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation Xrotation"),
               9, "duplicate channel 'Xrotation' in joint 'Chest'");
}

TEST(BvhParseErrors, ChannelCountMismatch) {
  // Count larger than the names: the next keyword is reached.
  expect_error(replace(kSmall, "CHANNELS 3 Zrotation", "CHANNELS 4 Zrotation"), 10,
               "expected channel name 4 of 4 in joint 'Chest' (Xposition .. Zrotation), got 'End' (CHANNELS count larger");
  // Count smaller than the names.
  expect_error(replace(kSmall, "CHANNELS 3 Zrotation", "CHANNELS 2 Zrotation"), 9,
               "joint 'Chest' declares CHANNELS 2 but lists more names: 'Yrotation'");
  expect_error(replace(kSmall, "CHANNELS 6 X", "CHANNELS 7 X"), 5, "CHANNELS count 7 in joint 'Hips' is more than 6");
  expect_error(replace(kSmall, "CHANNELS 3 Zrotation", "CHANNELS three Zrotation"), 9,
               "expected a non-negative integer for the CHANNELS count, got 'three'");
}

TEST(BvhParseErrors, StructuralMistakes) {
  expect_error(replace(kSmall, "    OFFSET 0 10 0\n", ""), 9, "expected OFFSET in joint 'Chest' before its children, got 'End'");
  expect_error(replace(kSmall, "      OFFSET 0 5 0\n", ""), 12, "expected OFFSET in End Site opened at line 10, got '}'");
  expect_error(replace(kSmall, "    OFFSET 0 10 0\n", "    OFFSET 0 10 0\n    OFFSET 0 10 0\n"), 9, "second OFFSET");
  expect_error(replace(kSmall, "      OFFSET 0 5 0\n", "      OFFSET 0 5 0\n      CHANNELS 0\n"), 13,
               "an End Site cannot have CHANNELS");
  expect_error(replace(kSmall, "JOINT Chest", "JOINT Hips"), 6, "duplicate joint name 'Hips'");
  expect_error(replace(kSmall, "    End Site", "    End Sight"), 10, "expected 'Site' after 'End', got 'Sight'");
  expect_error(replace(kSmall, "    CHANNELS 3", "    CHANELS 3"), 9,
               "expected OFFSET, CHANNELS, JOINT, End Site or '}' in joint 'Chest', got 'CHANELS'");
}

TEST(BvhParseErrors, AbsurdSizes) {
  ParseLimits limits;
  limits.max_joints = 1;
  expect_error(kSmall, 6, "too many joints (more than 1)", limits);
  limits = ParseLimits{};
  limits.max_values = 17;  // 2 frames x 9 channels = 18
  expect_error(kSmall, 17, "Frames 2 x 9 channels exceeds the limit of 17 values", limits);
  // The default limit: 50M values; a huge Frames fails before allocating.
  expect_error(replace(kSmall, "Frames: 2", "Frames: 10000000"), 17, "exceeds the limit of 50000000 values");
  expect_error(replace(kSmall, "Frames: 2", "Frames: 99999999999999999999999"), 17, "Frames '99999999999999999999999' is too large");
  // Default joint cap 4096: a generated chain of 4097 joints.
  std::string deep = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\n";
  for (int i = 1; i <= 4096; ++i) deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
  expect_error(deep, 4 + 4096 * 3 - 2, "too many joints (more than 4096)");
}

TEST(BvhParseErrors, NoChannelsButFrameValues) {
  const std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0.5\n";
  expect_error(text, 9, "the hierarchy has no channels, so no frame values are expected, got '0.5'");
}

// Damaged input never crashes or hangs: random byte edits, insertions,
// deletions and truncations of a valid file either parse into a consistent
// clip or fail with a line inside the text (this also runs under ASan/UBSan).
TEST(BvhParse, DamagedInputFailsCleanly) {
  std::mt19937 rng(1234);
  const std::string base = kSmall;
  const char alphabet[] = "{}\n\r\t -+.0123456789eEXYZpositionrtJOINTEndSiteFrames:MOTION\0\xff";
  int parsed = 0, failed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % (text.size() + 1);
      const char c = alphabet[rng() % (sizeof alphabet - 1)];
      switch (rng() % 4) {
        case 0: if (at < text.size()) text[at] = c; break;
        case 1: text.insert(text.begin() + static_cast<long>(at), c); break;
        case 2: if (at < text.size()) text.erase(at, 1 + rng() % 8); break;
        case 3: text.resize(at); break;
      }
    }
    ParseError error;
    const auto clip = parse(text, "fuzz.bvh", &error);
    std::size_t lines = 1;
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) ++lines;
    if (clip) {
      ++parsed;
      ASSERT_EQ(clip->values.size(), clip->frame_count * clip->channel_count) << text;
      ASSERT_GT(clip->frame_time, 0.0);
      for (float v : clip->values) ASSERT_TRUE(std::isfinite(v));
      for (std::size_t j = 1; j < clip->joints.size(); ++j) ASSERT_LT(clip->joints[j].parent, static_cast<int>(j));
    } else {
      ++failed;
      ASSERT_FALSE(error.message.empty());
      ASSERT_GE(error.line, 1u) << error.to_string();
      ASSERT_LE(error.line, lines) << error.to_string() << "\n" << text;
    }
  }
  EXPECT_GT(failed, 1000);
  EXPECT_GT(parsed, 10);  // some edits are harmless (e.g. a digit changed)
}

}  // namespace
}  // namespace interpose::bvh
