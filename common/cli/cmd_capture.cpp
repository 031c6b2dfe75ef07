// `interpose capture analyze FILE... [--json] [--left-foot NAME --right-foot NAME]`:
// per BVH walking take, the estimated speed, turn rate and slope, the walking
// section used and any messiness found (root jumps, invalid frames,
// standing), from interpose/capture/capture_clip.h.
//
// `interpose capture gait --by speed|turn|slope FILE... --out-bvh DIR [--at VALUE] [--cycles N]`:
// builds the gait grid from the takes (capture_gait.h, the same builder as
// the synthetic gait), prints the per-take report, and exports a synthesized
// walk at VALUE (default: halfway between the two lowest estimates) as BVH
// (metres, ZXY) via interpose::bvh, so it can be looked at in any viewer.
// Turn grids carry per-cycle rotations, so the exported walk turns; with
// --straighten-turns the cycles are straightened and the export re-applies
// the turn at the requested rate (capture::turn_heading).
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "command.h"
#include "interpose/bvh/export.h"
#include "interpose/capture/capture_gait.h"
#include "interpose/synthesis/motion_window.h"

namespace po = boost::program_options;

namespace {

using namespace interpose;

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::vector<capture::CaptureClip> load_all(const std::vector<std::string>& files, const capture::LoadOptions& load) {
  std::vector<capture::CaptureClip> takes;
  for (const std::string& f : files) {
    std::string error;
    auto take = capture::load_capture(f, load, &error);
    if (!take) throw std::runtime_error(error);
    takes.push_back(std::move(*take));
  }
  return takes;
}

int run_analyze(const std::vector<std::string>& args) {
  po::options_description options("interpose capture analyze FILE... [--json]");
  std::vector<std::string> files;
  capture::LoadOptions load;
  capture::AnalysisOptions analysis;
  options.add_options()("file", po::value(&files), "BVH walking takes")(
      "json", po::bool_switch(), "JSON output")("left-foot", po::value(&load.feet.left), "left foot joint or site name")(
      "right-foot", po::value(&load.feet.right), "right foot joint or site name")(
      "walk-speed", po::value(&analysis.walk_speed_m_s)->default_value(analysis.walk_speed_m_s),
      "root speed that counts as walking, m/s")(
      "contact-fraction", po::value(&analysis.contact_speed_fraction)->default_value(analysis.contact_speed_fraction),
      "foot contact threshold, fraction of the mean root speed")(
      "section-rate", po::value(&analysis.section_rate_hz)->default_value(analysis.section_rate_hz),
      "analysis rate of the walking section, Hz (0: the take's)");
  po::positional_options_description positional;
  positional.add("file", -1);
  const auto parsed = interpose::cli::parse_arguments(args, options, positional);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (files.empty()) throw std::invalid_argument("give one or more BVH files");
  const bool json = vm["json"].as<bool>();
  if (json) std::cout << "[";
  bool any_rejected = false;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::string error;
    const auto take = capture::load_capture(files[i], load, &error);
    if (!take) throw std::runtime_error(error);
    const capture::ClipAnalysis a = capture::analyze_clip(*take, analysis);
    any_rejected |= a.rejected;
    if (json) {
      std::cout << (i ? "," : "") << "\n  {\"file\": " << json_string(a.file) << ", \"frames\": " << a.source_frames
                << ", \"fps\": " << a.frame_rate_hz << ", \"left_foot\": " << json_string(take->feet.left)
                << ", \"right_foot\": " << json_string(take->feet.right) << ", \"rejected\": "
                << (a.rejected ? "true" : "false");
      if (a.rejected) std::cout << ", \"reason\": " << json_string(a.reject_reason);
      else
        std::cout << ", \"first_frame\": " << a.first_frame << ", \"last_frame\": " << a.last_frame
                  << ", \"speed_m_s\": " << a.speed_m_s << ", \"turn_rate_deg_s\": " << a.turn_rate_deg_s
                  << ", \"slope_deg\": " << a.slope_deg << ", \"root_slope_deg\": " << a.root_slope_deg
                  << ", \"cycle_duration_s\": " << a.cycle_duration_s << ", \"step_length_m\": " << a.step_length_m
                  << ", \"left_touchdowns\": " << a.left_touchdowns << ", \"right_touchdowns\": " << a.right_touchdowns;
      std::cout << ", \"issues\": [";
      for (std::size_t k = 0; k < a.issues.size(); ++k)
        std::cout << (k ? ", " : "") << "{\"kind\": \"" << capture::issue_kind_name(a.issues[k].kind)
                  << "\", \"frame\": " << a.issues[k].frame << ", \"trimmed\": " << (a.issues[k].trimmed ? "true" : "false")
                  << ", \"message\": " << json_string(a.issues[k].message) << "}";
      std::cout << "]}";
      continue;
    }
    std::cout << a.file << "  (" << a.source_frames << " frames at " << a.frame_rate_hz << " fps; feet '"
              << take->feet.left << "' / '" << take->feet.right << "')\n";
    if (a.rejected) {
      std::cout << "  REJECTED: " << a.reject_reason << "\n";
    } else {
      std::cout << "  walking frames " << a.first_frame << ".." << a.last_frame << " (" << a.frames_used() << ")\n"
                << "  speed " << a.speed_m_s << " m/s, turn rate " << a.turn_rate_deg_s << " deg/s, slope "
                << a.slope_deg << " deg (root " << a.root_slope_deg << " deg)\n"
                << "  cycle " << a.cycle_duration_s << " s, step " << a.step_length_m << " m, touchdowns L "
                << a.left_touchdowns << " R " << a.right_touchdowns << "\n";
    }
    for (const capture::ClipIssue& issue : a.issues)
      std::cout << "  " << capture::issue_kind_name(issue.kind) << ": " << issue.message << "\n";
  }
  if (json) std::cout << "\n]\n";
  return any_rejected ? 1 : 0;
}

int run_gait(const std::vector<std::string>& args) {
  po::options_description options("interpose capture gait --by speed|turn|slope FILE... --out-bvh DIR [--at VALUE]");
  std::vector<std::string> files;
  std::string by, out_dir;
  double cycles = 3.0, fps = 60.0;
  capture::LoadOptions load;
  capture::CaptureGaitOptions gait;
  options.add_options()("file", po::value(&files), "BVH walking takes")(
      "by", po::value(&by)->required(), "grid parameter: speed | turn | slope")(
      "out-bvh", po::value(&out_dir)->required(), "output directory for the synthesized BVH")(
      "at", po::value<double>(), "parameter value to synthesize (default: halfway between the two lowest takes)")(
      "cycles", po::value(&cycles)->default_value(3.0), "cycles to export")(
      "fps", po::value(&fps)->default_value(60.0), "output frame rate, Hz")(
      "left-foot", po::value(&load.feet.left), "left foot joint or site name")(
      "right-foot", po::value(&load.feet.right), "right foot joint or site name")(
      "straighten-turns", po::bool_switch(&gait.straighten_turns),
      "--by turn: straighten the takes instead of storing per-cycle rotations");
  po::positional_options_description positional;
  positional.add("file", -1);
  const auto parsed = interpose::cli::parse_arguments(args, options, positional);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  const auto family = capture::parse_gait_family(by);
  if (!family) throw std::invalid_argument("--by must be speed, turn or slope, got '" + by + "'");
  if (files.size() < 2) throw std::invalid_argument("give at least two BVH takes");
  if (!(cycles > 0.0) || !std::isfinite(cycles) || cycles > 1000.0) throw std::invalid_argument("--cycles must be in (0, 1000]");
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 10000.0) throw std::invalid_argument("--fps must be in (0, 10000]");

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<capture::CaptureClip> takes = load_all(files, load);
  const auto t1 = std::chrono::steady_clock::now();
  std::string error;
  capture::CaptureGaitReport report;
  const auto database = capture::build_capture_gait(*family, takes, gait, &report, &error);
  if (!database) throw std::runtime_error(error);
  const auto t2 = std::chrono::steady_clock::now();
  std::cout << "grid " << capture::gait_grid_name(*family) << " over " << capture::gait_parameter_name(*family) << ": "
            << database->grids()[0].grid.node_count() << " nodes, " << database->grids()[0].sample_count
            << " samples, " << database->skeleton().segment_count() << " segments (load "
            << std::chrono::duration<double>(t1 - t0).count() << " s, build "
            << std::chrono::duration<double>(t2 - t1).count() << " s)\n";
  for (const capture::CaptureClipReport& c : report.clips) {
    std::cout << "  " << c.file << ": frames " << c.first_frame << ".." << c.last_frame << " of " << c.source_frames
              << ", " << capture::gait_parameter_name(*family) << " " << c.parameter << " (cut cycle; whole take "
              << c.take_parameter << "), cycle " << c.cycle_duration_s
              << " s, step " << c.step_length_m << " m, heading aligned " << c.heading_aligned_deg
              << " deg, seam " << c.seam_position_before_m << " -> " << c.seam_position_after_m << " m\n";
    for (const std::string& t : c.trims) std::cout << "    trimmed: " << t << "\n";
  }
  for (const std::string& n : report.notes) std::cout << "  note: " << n << "\n";
  std::vector<float> params;
  for (const capture::CaptureClipReport& c : report.clips) params.push_back(c.parameter);
  std::sort(params.begin(), params.end());
  const float at = vm.count("at") ? static_cast<float>(vm["at"].as<double>()) : 0.5f * (params[0] + params[1]);
  if (!std::isfinite(at)) throw std::invalid_argument("--at must be finite");
  synthesis::MotionWindow window;
  if (const auto st = synthesis::MotionWindow::Compute(*database, 0, {&at, 1}, &window); !st)
    throw std::runtime_error(st.error);
  auto played = capture::play_gait(*database, at, at, cycles * window.duration, fps, &error);
  if (!played) throw std::runtime_error(error);
  // Turn grids store straightened cycles (capture_gait.h); put the turn back for viewing.
  if (*family == capture::GaitFamily::kTurn && gait.straighten_turns) capture::turn_heading(*played, at * 3.14159265358979323846 / 180.0, 0.0);
  std::filesystem::create_directories(out_dir);
  char name[128];
  std::snprintf(name, sizeof name, "%s_%.3f.bvh", capture::gait_grid_name(*family), static_cast<double>(at));
  const std::filesystem::path path = std::filesystem::path(out_dir) / name;
  std::vector<motion::Pose> poses;
  for (std::size_t f = 0; f < played->frame_count(); ++f) {
    motion::Pose pose(played->segment_count);
    std::copy(played->frame(f).data, played->frame(f).data + played->floats_per_pose(), pose.view().data);
    poses.push_back(std::move(pose));
  }
  if (!bvh::save_bvh(path, database->skeleton(), poses, 1.0 / fps, {}, &error)) throw std::runtime_error(error);
  // No-pop figure: a sweep over the whole range against the data's own largest per-frame move.
  const auto sweep = capture::play_gait(*database, params.front(), params.back(), 6.0 * window.duration, fps, &error);
  if (!sweep) throw std::runtime_error(error);
  double data_move = 0.0;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const motions::Clip section = capture::walking_section(takes[i], report.clips[i].analysis);
    data_move = std::max(data_move, capture::max_frame_displacement(section) * section.frame_rate_hz / fps);
  }
  std::cout << "sweep " << params.front() << " -> " << params.back() << " over " << 6.0 * window.duration
            << " s: largest per-frame segment move " << capture::max_frame_displacement(*sweep)
            << " m, data's own (at " << fps << " Hz) " << data_move << " m\n";
  const motion::Vec3 d = window.cycle_displacement;
  std::cout << "at " << capture::gait_parameter_name(*family) << " = " << at << (window.location.outside() ? " (clamped)" : "")
            << ": cycle " << window.duration << " s, displacement (" << d.x << ", " << d.y << ", " << d.z
            << ") m per cycle; wrote " << played->frame_count() << " frames to " << path.string() << "\n";
  return 0;
}

const interpose::cli::Registration reg_analyze{"capture analyze",
                                               "estimate speed, turn rate and slope of BVH walking takes; report messy frames",
                                               &run_analyze};
const interpose::cli::Registration reg_gait{"capture gait",
                                            "build a gait grid from BVH takes by speed|turn|slope and export a synthesized walk",
                                            &run_gait};

}  // namespace
