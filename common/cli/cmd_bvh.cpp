// `interpose bvh positions FILE --frames LIST [--json]`: world position of
// every joint (and End Site) of a BVH file at the given frames, in metres and
// in the file's units, so an import can be checked against another tool.
// `interpose bvh info FILE`: what the importer made of a file (joints, frames,
// units, translation rule, root jumps).
// `interpose bvh convert IN OUT`: import and re-export (metres by default,
// ZXY or ZYX Euler angles), e.g. to check a file or normalize it for Blender.
#include <boost/program_options.hpp>
#include <charconv>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "command.h"
#include "interpose/bvh/convert.h"
#include "interpose/bvh/discontinuity.h"
#include "interpose/bvh/export.h"
#include "interpose/bvh/raw.h"

namespace po = boost::program_options;

namespace {

struct Loaded {
  interpose::bvh::RawClip raw;
  interpose::bvh::Clip clip;
};

void add_import_options(po::options_description& options) {
  options.add_options()("units-to-metres", po::value<float>()->default_value(0.0f),
                        "scale from file units to metres (0 = guess from the skeleton size)")(
      "translation", po::value<std::string>()->default_value("auto"),
      "position channels: auto | offset+channels | channels (channels replace OFFSET)");
}

Loaded load(const std::string& file, const po::variables_map& vm) {
  interpose::bvh::ParseError parse_error;
  std::optional<interpose::bvh::RawClip> raw = interpose::bvh::load(file, &parse_error);
  if (!raw) throw std::runtime_error(parse_error.to_string());
  interpose::bvh::ConvertOptions options;
  options.units_to_metres = vm["units-to-metres"].as<float>();
  const std::string rule = vm["translation"].as<std::string>();
  if (rule == "auto")
    options.translation = interpose::bvh::TranslationRule::kAuto;
  else if (rule == "offset+channels")
    options.translation = interpose::bvh::TranslationRule::kOffsetPlusChannels;
  else if (rule == "channels")
    options.translation = interpose::bvh::TranslationRule::kChannelsReplaceOffset;
  else
    throw std::runtime_error("--translation: expected auto, offset+channels or channels, got '" + rule + "'");
  std::string error;
  std::optional<interpose::bvh::Clip> clip = interpose::bvh::convert(*raw, options, &error);
  if (!clip) throw std::runtime_error(error);
  return Loaded{std::move(*raw), std::move(*clip)};
}

std::size_t parse_index(std::string_view s, std::string_view list) {
  std::size_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size())
    throw std::runtime_error("--frames: expected a frame number or range A-B, got '" + std::string(s) + "' in '" +
                             std::string(list) + "'");
  return v;
}

// "0,10,20-25" -> 0 10 20 21 22 23 24 25; "last" is the final frame.
std::vector<std::size_t> parse_frames(const std::string& list, std::size_t frame_count) {
  std::vector<std::size_t> frames;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view item = std::string_view(list).substr(start, comma - start);
    const std::size_t dash = item.find('-');
    auto index = [&](std::string_view s) { return s == "last" && frame_count > 0 ? frame_count - 1 : parse_index(s, list); };
    const std::size_t a = index(dash == std::string_view::npos ? item : item.substr(0, dash));
    const std::size_t b = dash == std::string_view::npos ? a : index(item.substr(dash + 1));
    if (b < a) throw std::runtime_error("--frames: range '" + std::string(item) + "' is descending");
    for (std::size_t f = a; f <= b; ++f) {
      if (f >= frame_count)
        throw std::runtime_error("--frames: frame " + std::to_string(f) + " out of range (the file has " +
                                 std::to_string(frame_count) + " frames, 0.." +
                                 std::to_string(frame_count == 0 ? 0 : frame_count - 1) + ")");
      frames.push_back(f);
    }
    start = comma + 1;
  }
  return frames;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", v);
  return buffer;
}

int run_positions(const std::vector<std::string>& args) {
  po::options_description options("interpose bvh positions FILE --frames LIST [--json]");
  options.add_options()("file", po::value<std::string>(), "BVH file")(
      "frames", po::value<std::string>()->default_value("0"), "frames: comma list of N, A-B or 'last'")(
      "json", po::bool_switch(), "JSON output");
  add_import_options(options);
  po::positional_options_description positional;
  positional.add("file", 1);
  const auto parsed = interpose::cli::parse_arguments(args, options, positional);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (!vm.count("file")) throw std::runtime_error("missing FILE (see --help)");
  const Loaded loaded = load(vm["file"].as<std::string>(), vm);
  const interpose::bvh::Clip& clip = loaded.clip;
  const std::vector<std::size_t> frames = parse_frames(vm["frames"].as<std::string>(), clip.poses.size());
  const float to_units = 1.0f / clip.units_to_metres;
  const auto& skeleton = clip.skeleton;
  const bool json = vm["json"].as<bool>();

  struct Point {
    std::string name;
    std::string kind;
    interpose::motion::Vec3 p;
  };
  auto points_at = [&](std::size_t f) {
    std::vector<Point> points;
    const interpose::motion::Pose& pose = clip.poses[f];
    for (std::size_t i = 0; i < skeleton.segment_count(); ++i)
      points.push_back({skeleton.segment(i).name, "joint", pose.position(i)});
    for (const auto& site : skeleton.sites())
      points.push_back({site.name, "end_site",
                        interpose::motion::transform_point(pose, static_cast<std::size_t>(site.segment), site.offset)});
    return points;
  };

  if (json) {
    std::cout << "{\"file\": " << json_string(loaded.raw.source) << ", \"unit\": \""
              << interpose::bvh::length_unit_name(clip.unit) << "\", \"units_to_metres\": " << clip.units_to_metres
              << ", \"unit_guessed\": " << (clip.unit_guessed ? "true" : "false") << ", \"translation\": \""
              << interpose::bvh::translation_rule_name(clip.translation) << "\", \"frame_time\": " << clip.frame_time
              << ", \"frames\": [";
    for (std::size_t k = 0; k < frames.size(); ++k) {
      std::cout << (k ? ", " : "") << "\n  {\"frame\": " << frames[k] << ", \"time\": " << number(frames[k] * clip.frame_time)
                << ", \"joints\": [";
      const auto points = points_at(frames[k]);
      for (std::size_t j = 0; j < points.size(); ++j) {
        const auto& p = points[j];
        std::cout << (j ? "," : "") << "\n    {\"name\": " << json_string(p.name) << ", \"kind\": \"" << p.kind
                  << "\", \"metres\": [" << number(p.p.x) << ", " << number(p.p.y) << ", " << number(p.p.z)
                  << "], \"file_units\": [" << number(p.p.x * to_units) << ", " << number(p.p.y * to_units) << ", "
                  << number(p.p.z * to_units) << "]}";
      }
      std::cout << "]}";
    }
    std::cout << "\n]}\n";
    return 0;
  }
  std::cout << loaded.raw.source << ": unit " << interpose::bvh::length_unit_name(clip.unit) << " ("
            << clip.units_to_metres << " m per unit" << (clip.unit_guessed ? ", guessed" : "") << "), translation "
            << interpose::bvh::translation_rule_name(clip.translation) << "\n";
  for (std::size_t f : frames) {
    std::cout << "frame " << f << " (t = " << number(f * clip.frame_time) << " s)\n";
    std::printf("  %-32s %12s %12s %12s   %12s %12s %12s\n", "joint", "x [m]", "y [m]", "z [m]", "x [file]",
                "y [file]", "z [file]");
    std::fflush(stdout);
    for (const auto& p : points_at(f))
      std::printf("  %-32s %12.6f %12.6f %12.6f   %12.5f %12.5f %12.5f\n",
                  (p.kind == "joint" ? p.name : "(end) " + p.name).c_str(), p.p.x, p.p.y, p.p.z, p.p.x * to_units,
                  p.p.y * to_units, p.p.z * to_units);
  }
  std::fflush(stdout);
  return 0;
}

int run_info(const std::vector<std::string>& args) {
  po::options_description options("interpose bvh info FILE");
  options.add_options()("file", po::value<std::string>(), "BVH file");
  add_import_options(options);
  po::positional_options_description positional;
  positional.add("file", 1);
  const auto parsed = interpose::cli::parse_arguments(args, options, positional);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (!vm.count("file")) throw std::runtime_error("missing FILE (see --help)");
  const Loaded loaded = load(vm["file"].as<std::string>(), vm);
  const auto& clip = loaded.clip;
  std::cout << "file          " << loaded.raw.source << "\n"
            << "joints        " << loaded.raw.joints.size() << " (root '" << loaded.raw.joints[0].name << "')\n"
            << "end sites     " << loaded.raw.end_sites.size() << "\n"
            << "channels      " << loaded.raw.channel_count << "\n"
            << "frames        " << clip.poses.size() << " at " << clip.fps() << " fps ("
            << clip.poses.size() * clip.frame_time << " s)\n"
            << "unit          " << interpose::bvh::length_unit_name(clip.unit) << " (" << clip.units_to_metres
            << " m per unit" << (clip.unit_guessed ? ", guessed from frame-0 extent " : ", given; frame-0 extent ")
            << clip.figure_extent_units << " units)\n"
            << "translation   " << interpose::bvh::translation_rule_name(clip.translation) << " ("
            << clip.translation_joints_matching << " of " << clip.translation_joints_tested
            << " non-root joints with position channels match OFFSET at frame 0)\n";
  for (std::size_t segment : {std::size_t{0}, interpose::bvh::body_root(clip.skeleton)}) {
    interpose::bvh::JumpOptions jump_options;
    jump_options.segment = segment;
    const auto jumps = interpose::bvh::find_position_jumps(clip.poses, clip.frame_time, jump_options);
    std::cout << (segment == 0 ? "root jumps    " : "body jumps    ") << jumps.size() << " ('"
              << clip.skeleton.segment(segment).name << "')\n";
    for (const auto& j : jumps)
      std::cout << "  frame " << j.frame - 1 << " -> " << j.frame << ": " << j.distance << " m\n";
    if (segment == interpose::bvh::body_root(clip.skeleton)) break;
  }
  return 0;
}

int run_convert(const std::vector<std::string>& args) {
  po::options_description options("interpose bvh convert IN OUT");
  options.add_options()("in", po::value<std::string>(), "BVH file to read")(
      "out", po::value<std::string>(), "BVH file to write")("order", po::value<std::string>()->default_value("zxy"),
                                                             "Euler order of the output: zxy | zyx")(
      "units-per-metre", po::value<float>()->default_value(1.0f), "output units per metre (1 = m, 100 = cm)");
  add_import_options(options);
  po::positional_options_description positional;
  positional.add("in", 1).add("out", 1);
  const auto parsed = interpose::cli::parse_arguments(args, options, positional);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (!vm.count("in") || !vm.count("out")) throw std::runtime_error("need IN and OUT (see --help)");
  const Loaded loaded = load(vm["in"].as<std::string>(), vm);
  interpose::bvh::ExportOptions export_options;
  const std::string order = vm["order"].as<std::string>();
  if (order == "zxy")
    export_options.order = interpose::bvh::EulerOrder::kZXY;
  else if (order == "zyx")
    export_options.order = interpose::bvh::EulerOrder::kZYX;
  else
    throw std::runtime_error("--order: expected zxy or zyx, got '" + order + "'");
  export_options.units_per_metre = vm["units-per-metre"].as<float>();
  std::string error;
  if (!interpose::bvh::save_bvh(vm["out"].as<std::string>(), loaded.clip.skeleton, loaded.clip.poses,
                                loaded.clip.frame_time, export_options, &error))
    throw std::runtime_error(error);
  std::cout << "wrote " << vm["out"].as<std::string>() << ": " << loaded.clip.poses.size() << " frames, "
            << loaded.clip.skeleton.segment_count() << " joints (read as "
            << interpose::bvh::length_unit_name(loaded.clip.unit) << ", "
            << interpose::bvh::translation_rule_name(loaded.clip.translation) << ")\n";
  return 0;
}

const interpose::cli::Registration reg_positions{"bvh positions",
                                                 "world position of every joint of a BVH file at given frames",
                                                 &run_positions};
const interpose::cli::Registration reg_info{"bvh info", "summary of a BVH import (units, rule, root jumps)",
                                            &run_info};
const interpose::cli::Registration reg_convert{"bvh convert", "re-export a BVH file (metres, ZXY/ZYX) after import",
                                               &run_convert};

}  // namespace
