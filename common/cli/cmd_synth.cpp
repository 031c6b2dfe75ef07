// Whole motions from parameters on the default database (catalog), written as
// BVH (bvh/export.h) and optionally CSV of world joint positions:
//   interpose synth reach --target X,Y,Z [--fps F] [--iterations N] --bvh FILE [--csv FILE]
//   interpose synth helix --centre X,Y,Z --radius R --pitch P --turns N [--axis X,Y,Z]
//                         [--speed M/S] [--fps F] --bvh FILE [--csv FILE]
//   interpose synth write --text "HELLO" --board-origin X,Y,Z [--board-right X,Y,Z]
//                         [--board-up X,Y,Z] --letter-height H [--start S] [--fps F]
//                         --bvh FILE [--csv FILE]
// Each prints what it did: duration, frames, key-instant hand error (reach),
// how far the hand departs from the path and how much of it was outside the
// static reach grid (helix), the pen-down hand error (write).
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "command.h"
#include "interpose/actions/path_motion.h"
#include "interpose/actions/reach_motion.h"
#include "interpose/bvh/export.h"
#include "interpose/catalog/default_database.h"

namespace po = boost::program_options;

namespace {

using namespace interpose;
using motion::Vec3;

Vec3 parse_vec3(const std::string& text, const char* option) {
  std::istringstream in(text);
  Vec3 v;
  char comma1 = 0, comma2 = 0;
  if (!(in >> v.x >> comma1 >> v.y >> comma2 >> v.z) || comma1 != ',' || comma2 != ',' || !(in >> std::ws).eof() ||
      !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw std::invalid_argument(std::string("--") + option + " expects three finite numbers X,Y,Z, got '" + text + "'");
  return v;
}

void check_rate(double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 10000.0) throw std::invalid_argument("--fps must be in (0, 10000]");
}

struct Loaded {
  motion::Database database;
  actions::ReachMotionSpace motion_space;
  reach::ReachSpace reach_space;
};

// The default database (built in memory) and its spaces. Heap-held so the
// spaces' pointers into the database stay valid.
std::unique_ptr<Loaded> load() {
  std::string error;
  auto db = catalog::build_default_database(nullptr, &error);
  if (!db) throw std::runtime_error(error);
  auto loaded = std::make_unique<Loaded>(Loaded{std::move(*db), {}, {}});
  auto ms = actions::ReachMotionSpace::Create(loaded->database, catalog::kReachMotionGrid, &error);
  if (!ms) throw std::runtime_error(error);
  loaded->motion_space = *ms;
  auto rs = reach::ReachSpace::Create(loaded->database.skeleton(), *loaded->database.find_grid(catalog::kReachGrid), &error);
  if (!rs) throw std::runtime_error(error);
  loaded->reach_space = *rs;
  return loaded;
}

void write_outputs(const motion::Skeleton& skeleton, const std::vector<motion::Pose>& frames, double fps,
                   const std::string& bvh_path, const std::string& csv_path) {
  std::string error;
  if (!bvh::save_bvh(bvh_path, skeleton, frames, 1.0 / fps, {}, &error))
    throw std::runtime_error("writing '" + bvh_path + "': " + error);
  if (csv_path.empty()) return;
  std::ofstream out(csv_path);
  if (!out) throw std::runtime_error("cannot write '" + csv_path + "'");
  out << "frame,time_s";
  for (const motion::SegmentDef& s : skeleton.segments()) out << "," << s.name << "_x," << s.name << "_y," << s.name << "_z";
  for (const motion::SiteDef& s : skeleton.sites()) out << "," << s.name << "_x," << s.name << "_y," << s.name << "_z";
  out << "\n";
  out.precision(6);
  out << std::fixed;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    out << f << "," << static_cast<double>(f) / fps;
    for (std::size_t s = 0; s < skeleton.segment_count(); ++s) {
      const Vec3 p = frames[f].position(s);
      out << "," << p.x << "," << p.y << "," << p.z;
    }
    for (const motion::SiteDef& site : skeleton.sites()) {
      const Vec3 p = motion::transform_point(frames[f], static_cast<std::size_t>(site.segment), site.offset);
      out << "," << p.x << "," << p.y << "," << p.z;
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error("error writing '" + csv_path + "'");
}

std::string outside_text(std::uint32_t mask) {
  std::string s;
  for (int d = 0; d < 3; ++d)
    if (mask & (1u << d)) s += "xyz"[d];
  return s;
}

int run_synth_reach(const std::vector<std::string>& args) {
  po::options_description options("interpose synth reach");
  std::string target_text, bvh_path, csv_path;
  double fps = 120.0;
  std::uint32_t iterations = 8;
  options.add_options()("target", po::value(&target_text)->required(), "right-hand target X,Y,Z, metres (y up, z forward)")
      ("fps", po::value(&fps)->default_value(120.0), "output frame rate, Hz")
      ("iterations", po::value(&iterations)->default_value(8), "key-instant accuracy iterations (0 = direct)")
      ("bvh", po::value(&bvh_path)->required(), "output BVH file")
      ("csv", po::value(&csv_path), "optional CSV of world joint positions");
  if (!interpose::cli::parse_arguments(args, options)) return 0;
  const Vec3 target = parse_vec3(target_text, "target");
  check_rate(fps);
  if (iterations > actions::ReachMotionOptions::kMaxIterations)
    throw std::invalid_argument("--iterations must be <= " + std::to_string(actions::ReachMotionOptions::kMaxIterations));

  const auto loaded = load();
  const std::size_t segments = loaded->database.skeleton().segment_count();
  actions::ReachMotionOptions reach_options;
  reach_options.max_iterations = iterations;
  actions::ReachMotionPlan plan;
  motion::Pose key(segments);
  if (const auto s = actions::ReachMotionPlanJob{&loaded->motion_space, target, reach_options, key.view(), &plan}.Run(); !s)
    throw std::runtime_error(s.error);
  const std::size_t count = actions::reach_motion_frame_count(plan, fps);
  std::vector<float> clip(count * motion::pose_float_count(segments));
  if (const auto s = actions::ReachMotionClipJob{&plan, fps, count, clip}.Run(); !s) throw std::runtime_error(s.error);
  std::vector<motion::Pose> frames(count, motion::Pose(segments));
  for (std::size_t k = 0; k < count; ++k)
    std::copy_n(clip.data() + k * motion::pose_float_count(segments), motion::pose_float_count(segments),
                frames[k].view().data);
  write_outputs(loaded->database.skeleton(), frames, fps, bvh_path, csv_path);
  std::printf("reach to (%.3f, %.3f, %.3f) m: duration %.3f s, %zu frames at %g Hz, key instant %.3f s\n",
              static_cast<double>(target.x), static_cast<double>(target.y), static_cast<double>(target.z),
              plan.duration_seconds, count, fps, plan.key_seconds);
  std::printf("key-instant hand error: direct %.3f mm, after %u iterations %.4f mm (%s)%s\n",
              static_cast<double>(plan.direct_error_m) * 1e3, plan.iterations,
              static_cast<double>(plan.key_error_m) * 1e3, plan.converged ? "converged" : "not converged",
              plan.outside_mask ? (", target outside the grid in " + outside_text(plan.outside_mask) + " (clamped)").c_str()
                                : "");
  std::printf("wrote %s%s%s\n", bvh_path.c_str(), csv_path.empty() ? "" : " and ", csv_path.c_str());
  return 0;
}

struct PathStats {
  std::size_t frames = 0, path_frames = 0, outside = 0, pen_frames = 0;
  double max_error = 0.0, sum_error = 0.0, pen_max = 0.0, pen_sum = 0.0;
};

template <typename FrameFn>
std::vector<motion::Pose> play_path(const actions::PathMotionPlan& plan, std::size_t segments, double fps, FrameFn&& frame,
                                    PathStats* stats) {
  const std::size_t count = static_cast<std::size_t>(std::floor((plan.start_seconds + plan.duration_seconds) * fps + 1e-9)) + 1;
  std::vector<motion::Pose> frames;
  motion::Pose scratch(segments);
  for (std::size_t k = 0; k < count; ++k) {
    motion::Pose pose(segments);
    actions::PathFrameInfo info;
    if (const auto s = frame(static_cast<double>(k) / fps, pose.view(), scratch.view(), &info); !s)
      throw std::runtime_error(s.error);
    if (info.phase == actions::PathPhase::kPath) {
      ++stats->path_frames;
      stats->outside += info.outside_mask ? 1 : 0;
      stats->max_error = std::max<double>(stats->max_error, info.error_m);
      stats->sum_error += info.error_m;
      if (info.pen_down) {
        ++stats->pen_frames;
        stats->pen_max = std::max<double>(stats->pen_max, info.error_m);
        stats->pen_sum += info.error_m;
      }
    }
    frames.push_back(std::move(pose));
  }
  stats->frames = count;
  return frames;
}

int run_synth_helix(const std::vector<std::string>& args) {
  po::options_description options("interpose synth helix");
  std::string centre_text, axis_text, bvh_path, csv_path;
  double fps = 120.0;
  actions::Helix helix;
  actions::PathMotionOptions path_options;
  options.add_options()("centre", po::value(&centre_text)->required(), "middle of the helix axis X,Y,Z, metres")
      ("axis", po::value(&axis_text)->default_value("0,0,1"), "axis direction X,Y,Z (default forward)")
      ("radius", po::value(&helix.radius)->required(), "radius, metres (> 0)")
      ("pitch", po::value(&helix.pitch)->required(), "advance per turn, metres (>= 0)")
      ("turns", po::value(&helix.turns)->required(), "number of turns (> 0)")
      ("speed", po::value(&path_options.helix_speed_m_s)->default_value(0.25), "hand speed along the helix, m/s")
      ("fps", po::value(&fps)->default_value(120.0), "output frame rate, Hz")
      ("bvh", po::value(&bvh_path)->required(), "output BVH file")
      ("csv", po::value(&csv_path), "optional CSV of world joint positions");
  if (!interpose::cli::parse_arguments(args, options)) return 0;
  helix.centre = parse_vec3(centre_text, "centre");
  helix.axis = parse_vec3(axis_text, "axis");
  if (const char* why = helix.validate()) throw std::invalid_argument(why);
  check_rate(fps);

  const auto loaded = load();
  const std::size_t segments = loaded->database.skeleton().segment_count();
  actions::PathMotionPlan plan;
  motion::Pose scratch(segments);
  if (const auto s = actions::HelixPlanJob{&loaded->motion_space, helix, path_options, scratch.view(), &plan}.Run(); !s)
    throw std::runtime_error(s.error);
  PathStats stats;
  const auto frames = play_path(
      plan, segments, fps,
      [&](double t, motion::PoseView out, motion::PoseView scr, actions::PathFrameInfo* info) {
        return actions::HelixFrameJob{&plan, &loaded->reach_space, helix, t, out, scr, info}.Run();
      },
      &stats);
  write_outputs(loaded->database.skeleton(), frames, fps, bvh_path, csv_path);
  std::printf("helix: %.3f m long; reach to its start %.3f s, path %.3f s, return %.3f s: %.3f s, %zu frames at %g Hz\n",
              helix.length(), plan.path_start_seconds, plan.path_seconds, plan.duration_seconds - plan.path_end_seconds,
              plan.duration_seconds, stats.frames, fps);
  std::printf("hand departs from the path by max %.2f mm, mean %.2f mm; %.1f%% of the path outside the reach grid "
              "(pulled in); approach key-instant error %.4f mm\n",
              stats.max_error * 1e3, stats.sum_error / std::max<std::size_t>(stats.path_frames, 1) * 1e3,
              100.0 * stats.outside / std::max<std::size_t>(stats.path_frames, 1),
              static_cast<double>(plan.approach.key_error_m) * 1e3);
  std::printf("wrote %s%s%s\n", bvh_path.c_str(), csv_path.empty() ? "" : " and ", csv_path.c_str());
  return 0;
}

int run_synth_write(const std::vector<std::string>& args) {
  po::options_description options("interpose synth write");
  std::string text, origin_text, right_text, up_text, bvh_path, csv_path;
  double fps = 120.0;
  writing::LayoutOptions layout;
  actions::PathMotionOptions path_options;
  options.add_options()("text", po::value(&text)->required(), "text to write (A-Z, 0-9, space)")
      ("board-origin", po::value(&origin_text)->required(), "baseline start of the first letter X,Y,Z, metres")
      ("board-right", po::value(&right_text)->default_value("-1,0,0"), "writing direction X,Y,Z (default: the figure's left to right)")
      ("board-up", po::value(&up_text)->default_value("0,1,0"), "letter up direction X,Y,Z")
      ("letter-height", po::value(&layout.letter_height)->required(), "cap height, metres (> 0)")
      ("start", po::value(&path_options.start_seconds)->default_value(0.0), "start time of the action, seconds")
      ("fps", po::value(&fps)->default_value(120.0), "output frame rate, Hz")
      ("bvh", po::value(&bvh_path)->required(), "output BVH file")
      ("csv", po::value(&csv_path), "optional CSV of world joint positions");
  if (!interpose::cli::parse_arguments(args, options)) return 0;
  writing::Board board;
  board.origin = parse_vec3(origin_text, "board-origin");
  board.right = parse_vec3(right_text, "board-right");
  board.up = parse_vec3(up_text, "board-up");
  check_rate(fps);
  if (!std::isfinite(path_options.start_seconds) || path_options.start_seconds < 0.0)
    throw std::invalid_argument("--start must be finite and >= 0");
  std::string error;
  const auto path = writing::layout_text(text, board, layout, &error);
  if (!path) throw std::invalid_argument(error);

  const auto loaded = load();
  const std::size_t segments = loaded->database.skeleton().segment_count();
  actions::PathMotionPlan plan;
  motion::Pose scratch(segments);
  if (const auto s = actions::WritingPlanJob{&loaded->motion_space, &*path, path_options, scratch.view(), &plan}.Run(); !s)
    throw std::runtime_error(s.error);
  PathStats stats;
  const auto frames = play_path(
      plan, segments, fps,
      [&](double t, motion::PoseView out, motion::PoseView scr, actions::PathFrameInfo* info) {
        return actions::WritingFrameJob{&plan, &loaded->reach_space, &*path, t, out, scr, info}.Run();
      },
      &stats);
  write_outputs(loaded->database.skeleton(), frames, fps, bvh_path, csv_path);
  std::printf("write \"%s\": %zu path points, %.3f m wide; start %.3f s, reach in %.3f s, writing %.3f s, return %.3f s: "
              "%zu frames at %g Hz\n",
              text.c_str(), path->points.size(), static_cast<double>(path->width), plan.start_seconds,
              plan.path_start_seconds, plan.path_seconds, plan.duration_seconds - plan.path_end_seconds, stats.frames, fps);
  std::printf("pen-down hand-to-path error: max %.4f mm, mean %.4f mm over %zu frames; %.1f%% of the path outside the "
              "reach grid\n",
              stats.pen_max * 1e3, stats.pen_sum / std::max<std::size_t>(stats.pen_frames, 1) * 1e3, stats.pen_frames,
              100.0 * stats.outside / std::max<std::size_t>(stats.path_frames, 1));
  std::printf("wrote %s%s%s\n", bvh_path.c_str(), csv_path.empty() ? "" : " and ", csv_path.c_str());
  return 0;
}

const interpose::cli::Registration reg_reach{"synth reach", "whole reach motion (rest -> target -> rest) -> BVH [+ CSV]",
                                             &run_synth_reach};
const interpose::cli::Registration reg_helix{"synth helix", "reach, follow a helix, return -> BVH [+ CSV]",
                                             &run_synth_helix};
const interpose::cli::Registration reg_write{"synth write", "chalkboard writing of a text -> BVH [+ CSV]",
                                             &run_synth_write};

}  // namespace
