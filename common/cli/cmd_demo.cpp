// `interpose demo`: synthesizes poses and motions on the embedded default
// database and prints what it did (the local part of the README's demo).
#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "command.h"
#include "interpose/catalog/default_database.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/reach/reach_query.h"
#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_window.h"

namespace po = boost::program_options;
using interpose::motion::Vec3;

namespace {

const char* kind_name(interpose::motion::MotionKind kind) {
  switch (kind) {
    case interpose::motion::MotionKind::kStaticPose: return "static poses";
    case interpose::motion::MotionKind::kFinite: return "finite motions";
    case interpose::motion::MotionKind::kCycle: return "cycles";
  }
  return "?";
}

int run_demo(const std::vector<std::string>& args) {
  po::options_description options("interpose demo");
  double walk_seconds = 4.0;
  options.add_options()(
      "walk-seconds", po::value<double>(&walk_seconds)->default_value(4.0), "length of the slope-sweep walk, s");
  if (!interpose::cli::parse_arguments(args, options)) return 0;
  if (!(walk_seconds > 0.0 && walk_seconds <= 600.0)) throw std::invalid_argument("--walk-seconds must be in (0, 600]");

  std::string error;
  interpose::catalog::DefaultDatabaseReport report;
  auto database = interpose::catalog::build_default_database(&report, &error);
  if (!database) throw std::runtime_error(error);
  const auto& db = *database;
  std::printf("default database: built in %.1f ms from the built-in synthetic actors, %zu segments, %zu payload bytes\n",
              report.build_seconds * 1e3, db.skeleton().segment_count(), db.payload_bytes());
  for (const auto& g : db.grids()) {
    std::printf("  grid %-15s %zu-D, %u nodes of %s, %u samples each\n", g.name.c_str(), g.grid.dimensions(),
                g.grid.node_count(), kind_name(g.kind), g.sample_count);
  }
  std::printf("  reach grid: max node residual %.4f mm after the builder's refinement\n",
              report.reach.max_residual_m * 1e3);

  // Reach: direct interpolation, then with limb lengths and refinement.
  auto space = interpose::reach::ReachSpace::Create(db.skeleton(), *db.find_grid(interpose::catalog::kReachGrid), &error);
  if (!space) throw std::runtime_error(error);
  const Vec3 lo = space->lower(), hi = space->upper();
  const Vec3 targets[] = {lo + 0.5f * (hi - lo), lo + Vec3(0.2f, 0.8f, 0.3f) * (hi - lo),
                          lo + Vec3(0.85f, 0.1f, 0.9f) * (hi - lo), lo + Vec3(0.37f, 0.41f, 0.66f) * (hi - lo),
                          hi + Vec3(0.2f, 0.0f, 0.0f)};
  interpose::motion::Pose pose(db.skeleton().segment_count());
  std::printf("\nreach (right hand) by trilinear interpolation of 8 example poses:\n");
  std::printf("  %-28s %-10s %-14s %-10s\n", "target (m)", "direct mm", "refined+limb mm", "clamped");
  for (const Vec3& t : targets) {
    interpose::reach::ReachOutcome direct, refined;
    interpose::reach::ReachJob job;
    job.space = &*space;
    job.target = t;
    job.output = pose.view();
    job.outcome = &direct;
    if (auto status = job.Run(); !status) throw std::runtime_error(status.error);
    job.enforce_limb_lengths = true;
    job.max_iterations = 4;
    job.outcome = &refined;
    if (auto status = job.Run(); !status) throw std::runtime_error(status.error);
    char where[64];
    std::snprintf(where, sizeof where, "(%.3f, %.3f, %.3f)", t.x, t.y, t.z);
    std::printf("  %-28s %-10.3f %-14.3f %s\n", where, direct.hand_error_m * 1e3, refined.hand_error_m * 1e3,
                direct.clamped() ? "yes (outside the grid)" : "no");
  }

  // Walk: the slope sweeps from -15 to +15 degrees while the phase carries on.
  const auto walk_index = db.find_grid_index(interpose::catalog::kWalkGrid);
  const auto& walk_axis = db.grids()[*walk_index].grid.axis(0);
  interpose::synthesis::GaitState state;
  interpose::synthesis::MotionWindow window;
  const double dt = 1.0 / 60.0;
  const int frames = static_cast<int>(std::lround(walk_seconds / dt));
  std::printf("\nwalk: %d frames at 60 Hz, slope swept %.1f -> %.1f degrees, phase kept across changes\n", frames,
              walk_axis.origin, walk_axis.last());
  std::printf("  %-7s %-10s %-8s %-10s %s\n", "t (s)", "slope deg", "phase", "cycle s", "hips (m)");
  for (int f = 0; f <= frames; ++f) {
    const float slope = walk_axis.origin + (walk_axis.last() - walk_axis.origin) * static_cast<float>(f) / frames;
    if (auto status = interpose::synthesis::MotionWindow::Compute(db, *walk_index, {&slope, 1}, &window); !status)
      throw std::runtime_error(status.error);
    interpose::synthesis::GaitStepJob step;
    step.window = &window;
    step.dt_seconds = f == 0 ? 0.0 : dt;
    step.state = &state;
    step.output = pose.view();
    if (auto status = step.Run(); !status) throw std::runtime_error(status.error);
    if (f % 30 == 0) {
      const Vec3 hips = pose.position(interpose::motion::tracker::kHips);
      std::printf("  %-7.2f %-10.2f %-8.3f %-10.3f (%.3f, %.3f, %.3f)\n", f * dt, slope, state.phase, window.duration,
                  hips.x, hips.y, hips.z);
    }
  }
  std::printf("\ndemo: done (%llu completed gait cycles)\n", static_cast<unsigned long long>(state.completed_cycles));
  return 0;
}

const interpose::cli::Registration reg{"demo", "synthesize reach poses and a slope-sweep walk on the default database",
                                       &run_demo};

}  // namespace
