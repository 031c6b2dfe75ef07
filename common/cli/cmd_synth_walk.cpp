// `interpose synth walk --slope DEG [--slope-end DEG] [--seconds S] [--fps F] [--csv FILE] [--bvh FILE]`:
// builds the built-in gait grid (synthetic walker at five slopes, cut,
// loop-blended, gridded: interpose/motions/synthetic_walker.h) and plays it
// with the run-time gait player (interpose/synthesis/gait_playback.h) at the
// given slope, or sweeping linearly from --slope to --slope-end, writing the
// world position of every segment origin and every site per frame as CSV,
// and/or the motion as BVH (bvh/export.h, metres, ZXY) for Blender or any
// BVH viewer.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "command.h"
#include "interpose/bvh/export.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/motions/synthetic_walker.h"
#include "interpose/synthesis/gait_playback.h"

namespace po = boost::program_options;

namespace {

using namespace interpose;

void write_csv(const motions::Clip& clip, const motion::Skeleton& skeleton, const std::vector<double>& slopes,
               const std::vector<double>& phases, std::ostream& out) {
  out << "frame,time_s,slope_deg,phase";
  for (const motion::SegmentDef& s : skeleton.segments()) out << "," << s.name << "_x," << s.name << "_y," << s.name << "_z";
  for (const motion::SiteDef& s : skeleton.sites()) out << "," << s.name << "_x," << s.name << "_y," << s.name << "_z";
  out << "\n";
  out.precision(6);
  out << std::fixed;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const motion::PoseConstView pose = clip.frame(f);
    out << f << "," << f / clip.frame_rate_hz << "," << slopes[f] << "," << phases[f];
    for (std::size_t s = 0; s < skeleton.segment_count(); ++s) {
      const motion::Vec3 p = pose.position(s);
      out << "," << p.x << "," << p.y << "," << p.z;
    }
    for (const motion::SiteDef& site : skeleton.sites()) {
      const motion::Vec3 p = motion::transform_point(pose, static_cast<std::size_t>(site.segment), site.offset);
      out << "," << p.x << "," << p.y << "," << p.z;
    }
    out << "\n";
  }
}

int run_synth_walk(const std::vector<std::string>& args) {
  po::options_description options("interpose synth walk");
  double slope = 0.0, seconds = 4.0, fps = 60.0;
  std::string csv, bvh;
  options.add_options()
      ("slope", po::value<double>(&slope)->required(), "slope in degrees (grid: -15 .. 15, clamped outside)")
      ("slope-end", po::value<double>(), "sweep the slope linearly from --slope to this value over the take")
      ("seconds", po::value<double>(&seconds)->default_value(4.0), "length of the output, seconds (> 0)")
      ("fps", po::value<double>(&fps)->default_value(60.0), "output frame rate, Hz (> 0)")
      ("csv", po::value<std::string>(&csv), "output CSV of world joint positions")
      ("bvh", po::value<std::string>(&bvh), "output BVH of the motion (metres)");
  const auto parsed = interpose::cli::parse_arguments(args, options);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (csv.empty() && bvh.empty()) throw std::invalid_argument("give --csv FILE and/or --bvh FILE");
  const double slope_end = vm.count("slope-end") ? vm["slope-end"].as<double>() : slope;
  if (!std::isfinite(slope) || !std::isfinite(slope_end)) throw std::invalid_argument("--slope must be finite");
  if (!(seconds > 0.0) || !std::isfinite(seconds)) throw std::invalid_argument("--seconds must be finite and > 0");
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 10000.0) throw std::invalid_argument("--fps must be in (0, 10000]");

  std::string error;
  const auto database = motions::synthetic_gait_database(nullptr, &error);
  if (!database) throw std::runtime_error(error);
  const std::size_t grid = *database->find_grid_index(motions::kWalkGridName);

  motions::Clip played;
  played.name = "synth_walk";
  played.segment_count = database->skeleton().segment_count();
  played.frame_rate_hz = fps;
  std::vector<double> slopes, phases;
  synthesis::GaitState state;
  synthesis::MotionWindow window;
  const auto frames = static_cast<std::size_t>(std::floor(seconds * fps)) + 1;
  for (std::size_t f = 0; f < frames; ++f) {
    const double s = frames > 1 ? slope + (slope_end - slope) * f / (frames - 1.0) : slope;
    const float parameter = static_cast<float>(s);
    if (const auto st = synthesis::MotionWindow::Compute(*database, grid, {&parameter, 1}, &window); !st)
      throw std::runtime_error(st.error);
    const synthesis::GaitStepJob step{&window, f == 0 ? 0.0 : 1.0 / fps, &state, played.append_frame()};
    if (const auto st = step.Run(); !st) throw std::runtime_error(st.error);
    slopes.push_back(s);
    phases.push_back(state.phase);
  }
  if (!csv.empty()) {
    std::ofstream out(csv);
    if (!out) throw std::runtime_error("cannot write '" + csv + "'");
    write_csv(played, database->skeleton(), slopes, phases, out);
    if (!out) throw std::runtime_error("error writing '" + csv + "'");
  }
  if (!bvh.empty()) {
    std::vector<motion::Pose> poses;
    for (std::size_t f = 0; f < played.frame_count(); ++f) {
      motion::Pose pose(played.segment_count);
      std::copy(played.frame(f).data, played.frame(f).data + played.floats_per_pose(), pose.view().data);
      poses.push_back(std::move(pose));
    }
    if (!bvh::save_bvh(bvh, database->skeleton(), poses, 1.0 / fps, {}, &error)) throw std::runtime_error(error);
  }
  std::cout << "wrote " << frames << " frames (" << seconds << " s at " << fps << " Hz, slope " << slope;
  if (slope_end != slope) std::cout << " -> " << slope_end;
  std::cout << " deg, cycle " << window.duration << " s, " << state.completed_cycles << " cycles) to";
  if (!csv.empty()) std::cout << " " << csv;
  if (!bvh.empty()) std::cout << " " << bvh;
  std::cout << "\n";
  return 0;
}

const interpose::cli::Registration reg{"synth walk",
                                       "gait at any slope (synthetic walker grid) -> CSV of joint positions / BVH",
                                       &run_synth_walk};

}  // namespace
