// `interpose eval reach [--json] [--targets N] [--seed S]`: builds the default
// reach grid (synthetic actor, reach_builder.h) and measures the run-time
// query (reach_query.h) over random targets inside the grid: hand error for
// direct computation, with limb-length enforcement and with iterative
// accuracy; iterations used; limb-length error; time per query.
// `interpose figures reach --out DIR`: SVG pictures in the spirit of the
// paper's Fig. 3: raw example hand positions, the resampled grid, and a few
// synthesized reach poses with their targets, each in front and side view.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "command.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/reach/reach_builder.h"
#include "interpose/reach/reach_query.h"
#include "interpose/reach/synthetic_actor.h"

namespace po = boost::program_options;
using interpose::motion::Vec3;

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  double median = 0, p95 = 0, p99 = 0, max = 0, mean = 0;
};

Stats stats(std::vector<float> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  s.median = at(0.5), s.p95 = at(0.95), s.p99 = at(0.99), s.max = v.back();
  double sum = 0;
  for (float x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

struct Mode {
  const char* name;
  bool limbs;
  std::uint32_t iterations;
};

int run_eval(const std::vector<std::string>& args) {
  po::options_description options("usage: interpose eval reach [--json] [--targets N] [--seed S]");
  options.add_options()("json", "machine-readable output")(
      "targets", po::value<std::size_t>()->default_value(3000), "random targets inside the grid")(
      "seed", po::value<unsigned>()->default_value(1), "seed of the random targets")(
      "iterations", po::value<std::uint32_t>()->default_value(4), "bound of the iterative accuracy mode")(
      "tolerance-mm", po::value<float>()->default_value(0.1f), "hand tolerance of the iterative mode, mm");
  const auto parsed = interpose::cli::parse_arguments(args, options);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  const std::size_t count = vm["targets"].as<std::size_t>();
  if (count == 0) throw std::runtime_error("--targets must be > 0");
  const std::uint32_t iterations = vm["iterations"].as<std::uint32_t>();
  const float tolerance = vm["tolerance-mm"].as<float>() * 1e-3f;
  if (!(tolerance > 0.0f)) throw std::runtime_error("--tolerance-mm must be > 0");

  const auto build_start = Clock::now();
  const interpose::reach::ReachBuild build = interpose::reach::build_default_reach_grid();
  const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - build_start).count();
  const interpose::motion::Skeleton& skeleton = interpose::motion::tracker_figure();
  std::string error;
  const auto space = interpose::reach::ReachSpace::Create(skeleton, build.grid, &error);
  if (!space) throw std::runtime_error(error);
  const auto session = interpose::reach::capture_reach_session();
  const auto example_grid = interpose::reach::build_example_grid(session, "reach_examples", &error);
  if (!example_grid) throw std::runtime_error(error);
  const auto index = interpose::reach::ExampleIndex::Create(*space, *example_grid, &error);
  if (!index) throw std::runtime_error(error);

  std::mt19937 rng(vm["seed"].as<unsigned>());
  std::vector<Vec3> targets(count);
  const Vec3 lo = space->lower(), hi = space->upper();
  for (Vec3& t : targets)
    for (int d = 0; d < 3; ++d) t[d] = std::uniform_real_distribution<float>(lo[d], hi[d])(rng);

  const Mode modes[] = {{"direct", false, 0},
                        {"limb_lengths", true, 0},
                        {"iterative", false, iterations},
                        {"iterative_limb_lengths", true, iterations}};
  interpose::motion::Pose pose(skeleton.segment_count());
  std::ostringstream json;
  std::ostringstream text;
  json << "{\n  \"grid\": {\"nodes\": " << build.grid.grid.node_count() << ", \"bytes\": " << build.report.grid_bytes
       << ", \"build_ms\": " << build_ms << ", \"max_node_residual_mm\": " << build.report.max_residual_m * 1e3
       << ", \"examples\": " << session.examples.size() << ", \"spacing_m\": [" << build.grid.grid.axis(0).spacing << ", "
       << build.grid.grid.axis(1).spacing << ", " << build.grid.grid.axis(2).spacing << "]},\n";
  json << "  \"targets\": " << count << ", \"seed\": " << vm["seed"].as<unsigned>() << ", \"tolerance_mm\": " << tolerance * 1e3
       << ",\n  \"modes\": {\n";
  char line[512];
  std::snprintf(line, sizeof line,
                "reach grid: %u nodes (%u x %u x %u, spacing %.3f/%.3f/%.3f m), %zu bytes, built in %.1f ms from %zu "
                "examples, max node residual %.4f mm\n%zu random targets inside the grid (seed %u)\n\n",
                build.grid.grid.node_count(), build.grid.grid.axis(0).nodes, build.grid.grid.axis(1).nodes,
                build.grid.grid.axis(2).nodes, build.grid.grid.axis(0).spacing, build.grid.grid.axis(1).spacing,
                build.grid.grid.axis(2).spacing, build.report.grid_bytes, build_ms, session.examples.size(),
                build.report.max_residual_m * 1e3, count, vm["seed"].as<unsigned>());
  text << line;
  std::snprintf(line, sizeof line, "%-24s %9s %9s %9s %9s %8s %8s %10s %9s\n", "mode", "median mm", "p95 mm", "p99 mm",
                "max mm", "iter avg", "iter max", "limb err", "ns/query");
  text << line;
  bool first = true;
  for (const Mode& mode : modes) {
    std::vector<float> errors, limb;
    std::uint64_t iteration_sum = 0;
    std::uint32_t iteration_max = 0;
    std::size_t converged = 0;
    for (const Vec3& t : targets) {
      interpose::reach::ReachOutcome outcome;
      const interpose::reach::ReachJob job{&*space, t, mode.limbs, mode.iterations, tolerance, pose.view(), &outcome};
      if (const auto status = job.Run(); !status) throw std::runtime_error(status.error);
      errors.push_back(outcome.hand_error_m * 1e3f);
      limb.push_back(interpose::reach::max_relative_limb_length_error(skeleton, pose));
      iteration_sum += outcome.iterations;
      iteration_max = std::max(iteration_max, outcome.iterations);
      converged += outcome.converged ? 1 : 0;
    }
    // Timing pass: the queries alone.
    const auto start = Clock::now();
    float sink = 0.0f;
    for (const Vec3& t : targets) {
      const interpose::reach::ReachJob job{&*space, t, mode.limbs, mode.iterations, tolerance, pose.view(), nullptr};
      (void)job.Run();
      sink += pose.position(0).y;
    }
    const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count() / static_cast<double>(count);
    if (!std::isfinite(sink)) throw std::runtime_error("non-finite pose");
    const Stats e = stats(errors), l = stats(limb);
    std::snprintf(line, sizeof line, "%-24s %9.4f %9.4f %9.4f %9.4f %8.2f %8u %10.2e %9.0f\n", mode.name, e.median, e.p95,
                  e.p99, e.max, static_cast<double>(iteration_sum) / static_cast<double>(count), iteration_max, l.max, ns);
    text << line;
    json << (first ? "" : ",\n") << "    \"" << mode.name << "\": {\"hand_error_mm\": {\"median\": " << e.median
         << ", \"p95\": " << e.p95 << ", \"p99\": " << e.p99 << ", \"max\": " << e.max
         << "}, \"iterations\": {\"mean\": " << static_cast<double>(iteration_sum) / static_cast<double>(count)
         << ", \"max\": " << iteration_max << "}, \"converged_fraction\": "
         << static_cast<double>(converged) / static_cast<double>(count)
         << ", \"limb_length_relative_error\": {\"median\": " << l.median << ", \"max\": " << l.max
         << "}, \"ns_per_query\": " << ns << "}";
    first = false;
  }
  // Nearest-example mode.
  {
    std::vector<float> errors;
    for (const Vec3& t : targets) {
      interpose::reach::ReachOutcome outcome;
      const interpose::reach::NearestExampleJob job{&*index, t, pose.view(), nullptr, &outcome};
      if (const auto status = job.Run(); !status) throw std::runtime_error(status.error);
      errors.push_back(outcome.hand_error_m * 1e3f);
    }
    const auto start = Clock::now();
    for (const Vec3& t : targets) (void)interpose::reach::NearestExampleJob{&*index, t, pose.view(), nullptr, nullptr}.Run();
    const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count() / static_cast<double>(count);
    const Stats e = stats(errors);
    std::snprintf(line, sizeof line, "%-24s %9.4f %9.4f %9.4f %9.4f %8s %8s %10.2e %9.0f\n", "nearest_example", e.median,
                  e.p95, e.p99, e.max, "-", "-", 0.0, ns);
    text << line;
    json << ",\n    \"nearest_example\": {\"hand_error_mm\": {\"median\": " << e.median << ", \"p95\": " << e.p95
         << ", \"p99\": " << e.p99 << ", \"max\": " << e.max << "}, \"ns_per_query\": " << ns << "}";
  }
  json << "\n  }\n}\n";
  std::cout << (vm.count("json") ? json.str() : text.str());
  return 0;
}

// ---------------------------------------------------------------------------
// Figures.

// One SVG file of side-by-side panels, each mapping a world rectangle
// (horizontal, vertical; metres) to a square of the picture.
class Svg {
 public:
  struct Panel {
    double x0, y0, x1, y1;  // world rectangle
    double left, top;       // pixel offset of the panel
  };
  static constexpr double kMargin = 30, kTitle = 40;

  Svg(std::string title, int columns, int rows = 1, double size = 420) : size_(size) {
    out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << columns * (size_ + kMargin) + kMargin << "\" height=\""
         << rows * (size_ + 2 * kMargin) + kTitle << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
         << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
         << "<text x=\"" << kMargin << "\" y=\"24\" font-size=\"16\">" << title << "</text>\n";
  }
  Panel panel(int column, double x0, double y0, double x1, double y1, const std::string& caption, int row = 0) {
    // Keep the aspect ratio: pad the shorter side.
    const double w = x1 - x0, h = y1 - y0, s = std::max(w, h);
    Panel p{x0 - (s - w) / 2, y0 - (s - h) / 2, x0 - (s - w) / 2 + s, y0 - (s - h) / 2 + s,
            kMargin + column * (size_ + kMargin), kTitle + row * (size_ + 2 * kMargin)};
    out_ << "<rect x=\"" << p.left << "\" y=\"" << p.top << "\" width=\"" << size_ << "\" height=\"" << size_
         << "\" fill=\"none\" stroke=\"#999\"/>\n<text x=\"" << p.left << "\" y=\"" << p.top + size_ + 18 << "\">"
         << caption << "</text>\n";
    return p;
  }
  std::pair<double, double> map(const Panel& p, double h, double v) const {
    return {p.left + (h - p.x0) / (p.x1 - p.x0) * size_, p.top + (1.0 - (v - p.y0) / (p.y1 - p.y0)) * size_};
  }
  void circle(const Panel& p, double h, double v, double r, const std::string& fill) {
    const auto [x, y] = map(p, h, v);
    out_ << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\"" << fill << "\"/>\n";
  }
  void polyline(const Panel& p, const std::vector<std::pair<double, double>>& points, const std::string& stroke,
                double width, const char* extra = "") {
    out_ << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\" " << extra << " points=\"";
    for (const auto& [h, v] : points) {
      const auto [x, y] = map(p, h, v);
      out_ << x << "," << y << " ";
    }
    out_ << "\"/>\n";
  }
  void line(const Panel& p, double h0, double v0, double h1, double v1, const std::string& stroke, double width) {
    polyline(p, {{h0, v0}, {h1, v1}}, stroke, width, "stroke-linecap=\"round\"");
  }
  void cross(const Panel& p, double h, double v, const std::string& stroke) {
    const auto [x, y] = map(p, h, v);
    out_ << "<path d=\"M" << x - 6 << "," << y - 6 << " L" << x + 6 << "," << y + 6 << " M" << x - 6 << "," << y + 6
         << " L" << x + 6 << "," << y - 6 << "\" stroke=\"" << stroke << "\" stroke-width=\"2\"/>\n";
  }
  void text(const Panel& p, double h, double v, const std::string& s, const std::string& fill) {
    const auto [x, y] = map(p, h, v);
    out_ << "<text x=\"" << x << "\" y=\"" << y << "\" fill=\"" << fill << "\">" << s << "</text>\n";
  }
  void write(const std::filesystem::path& path) {
    std::ofstream file(path);
    file << out_.str() << "</svg>\n";
    if (!file) throw std::runtime_error("cannot write " + path.string());
  }

 private:
  double size_;
  std::ostringstream out_;
};

const char* kPlaneColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};

Vec3 site(interpose::motion::PoseConstView pose, const char* name) {
  const auto& skeleton = interpose::motion::tracker_figure();
  const auto& s = skeleton.sites()[*skeleton.find_site(name)];
  return interpose::motion::transform_point(pose, static_cast<std::size_t>(s.segment), s.offset);
}

// Stick figure: each bone as a segment in the panel's projection.
void stick_figure(Svg& svg, const Svg::Panel& p, interpose::motion::PoseConstView pose, bool side, const std::string& colour) {
  namespace tr = interpose::motion::tracker;
  const auto& skeleton = interpose::motion::tracker_figure();
  auto project = [&](const Vec3& v) { return std::pair<double, double>{side ? v.z : v.x, v.y}; };
  auto bone = [&](const Vec3& a, const Vec3& b, double width) {
    const auto [h0, v0] = project(a);
    const auto [h1, v1] = project(b);
    svg.line(p, h0, v0, h1, v1, colour, width);
  };
  auto attach = [&](std::size_t segment) {
    return interpose::motion::transform_point(pose, static_cast<std::size_t>(skeleton.segment(segment).parent),
                                              skeleton.segment(segment).attach);
  };
  const Vec3 hips = pose.position(tr::kHips), chest = pose.position(tr::kChest);
  bone(attach(tr::kLeftLowerLeg), attach(tr::kRightLowerLeg), 3);
  bone(hips, chest, 3);
  bone(attach(tr::kLeftLowerArm), attach(tr::kRightLowerArm), 3);
  bone(chest, site(pose, "head"), 2);
  for (std::size_t limb : {tr::kLeftLowerArm, tr::kRightLowerArm, tr::kLeftLowerLeg, tr::kRightLowerLeg}) {
    bone(attach(limb), pose.position(limb), 3);
  }
  bone(pose.position(tr::kLeftLowerArm), site(pose, "left_hand"), 3);
  bone(pose.position(tr::kRightLowerArm), site(pose, "right_hand"), 3);
  bone(pose.position(tr::kLeftLowerLeg), site(pose, "left_foot"), 3);
  bone(pose.position(tr::kRightLowerLeg), site(pose, "right_foot"), 3);
  const auto [hh, hv] = project(site(pose, "head"));
  svg.circle(p, hh, hv, 9, colour);
}

int run_figures(const std::vector<std::string>& args) {
  po::options_description options("usage: interpose figures reach --out DIR");
  options.add_options()("out", po::value<std::string>(), "output directory (created if missing)");
  const auto parsed = interpose::cli::parse_arguments(args, options);
  if (!parsed) return 0;
  const po::variables_map& vm = *parsed;
  if (!vm.count("out")) throw std::runtime_error("--out DIR is required");
  const std::filesystem::path dir = vm["out"].as<std::string>();
  std::filesystem::create_directories(dir);

  const auto session = interpose::reach::capture_reach_session();
  const interpose::reach::ReachBuild build = interpose::reach::build_default_reach_grid();
  std::string error;
  const auto space = interpose::reach::ReachSpace::Create(interpose::motion::tracker_figure(), build.grid, &error);
  if (!space) throw std::runtime_error(error);
  const Vec3 lo = space->lower(), hi = space->upper();

  // Views: front (x horizontal, the figure's left to the right as seen facing
  // it) and side (z horizontal, forward to the right), y up.
  const double x0 = -0.6, x1 = 0.15, y0 = 0.75, y1 = 1.75, z0 = 0.15, z1 = 0.6;

  {  // 3a: raw example hand positions, lines in capture order, colour per plane.
    Svg svg("Fig. 3a: captured example hand positions (" + std::to_string(session.examples.size()) +
                " examples, 4 planes x 9 lines)", 2);
    const auto front = svg.panel(0, x0, y0, x1, y1, "front: x (figure's left to the right) / y");
    const auto side = svg.panel(1, z0, y0, z1, y1, "side: z (forward to the right) / y");
    for (std::size_t k = 0; k < session.planes.size(); ++k)
      for (const auto& line : session.planes[k]) {
        std::vector<std::pair<double, double>> f, s;
        for (auto e : line) {
          const Vec3 h = site(session.examples[e].pose, "right_hand");
          f.push_back({h.x, h.y}), s.push_back({h.z, h.y});
        }
        svg.polyline(front, f, kPlaneColours[k % 6], 1);
        svg.polyline(side, s, kPlaneColours[k % 6], 1);
        for (std::size_t i = 0; i < f.size(); ++i) {
          svg.circle(front, f[i].first, f[i].second, 2.5, kPlaneColours[k % 6]);
          svg.circle(side, s[i].first, s[i].second, 2.5, kPlaneColours[k % 6]);
        }
      }
    svg.write(dir / "reach_examples.svg");
  }
  {  // 3b: the resampled grid: node hand positions (FK of the node poses) joined along x and y.
    const auto& grid = build.grid.grid;
    Svg svg("Fig. 3b: resampled grid (" + std::to_string(grid.axis(0).nodes) + " x " + std::to_string(grid.axis(1).nodes) +
                " x " + std::to_string(grid.axis(2).nodes) + " nodes, hand of each node pose by forward kinematics)", 2);
    const auto front = svg.panel(0, x0, y0, x1, y1, "front: x / y, colour = z layer");
    const auto side = svg.panel(1, z0, y0, z1, y1, "side: z / y");
    auto node_hand = [&](std::uint32_t i, std::uint32_t j, std::uint32_t k) {
      const std::array<std::uint32_t, 3> n{i, j, k};
      return space->site_position(space->node_pose(grid.flat_index(n)));
    };
    for (std::uint32_t k = 0; k < grid.axis(2).nodes; ++k) {
      const std::string colour = kPlaneColours[k % 6];
      for (std::uint32_t j = 0; j < grid.axis(1).nodes; ++j) {
        std::vector<std::pair<double, double>> f;
        for (std::uint32_t i = 0; i < grid.axis(0).nodes; ++i) f.push_back({node_hand(i, j, k).x, node_hand(i, j, k).y});
        svg.polyline(front, f, colour, 0.8);
      }
      for (std::uint32_t i = 0; i < grid.axis(0).nodes; ++i) {
        std::vector<std::pair<double, double>> f;
        for (std::uint32_t j = 0; j < grid.axis(1).nodes; ++j) f.push_back({node_hand(i, j, k).x, node_hand(i, j, k).y});
        svg.polyline(front, f, colour, 0.8);
      }
    }
    for (std::uint32_t i = 0; i < grid.axis(0).nodes; i += grid.axis(0).nodes - 1)
      for (std::uint32_t j = 0; j < grid.axis(1).nodes; ++j) {
        std::vector<std::pair<double, double>> s;
        for (std::uint32_t k = 0; k < grid.axis(2).nodes; ++k) s.push_back({node_hand(i, j, k).z, node_hand(i, j, k).y});
        svg.polyline(side, s, "#555", 0.8);
      }
    for (std::uint32_t node = 0; node < grid.node_count(); ++node) {
      const Vec3 h = space->site_position(space->node_pose(node));
      const std::uint32_t k = node / grid.stride(2);
      svg.circle(front, h.x, h.y, 2, kPlaneColours[k % 6]);
      svg.circle(side, h.z, h.y, 2, kPlaneColours[k % 6]);
    }
    svg.write(dir / "reach_grid.svg");
  }
  {  // Synthesized reach poses (iterative accuracy + limb lengths) with their targets.
    const std::vector<Vec3> targets = {Vec3(lo.x + 0.02f, lo.y + 0.02f, hi.z - 0.01f),  // low, far, right
                                       Vec3(hi.x - 0.02f, hi.y - 0.03f, lo.z + 0.01f),  // high, near, across the body
                                       Vec3(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y), 0.5f * (lo.z + hi.z)),
                                       Vec3(-0.1f, lo.y + 0.05f, lo.z + 0.02f)};
    Svg svg("Synthesized reach poses (refined, limb lengths enforced); cross: target, dashed: grid box",
            static_cast<int>(targets.size()), 2, 300);
    interpose::motion::Pose pose(interpose::motion::tracker::kSegmentCount);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      interpose::reach::ReachOutcome outcome;
      const interpose::reach::ReachJob job{&*space, targets[i], true, 8, 1e-4f, pose.view(), &outcome};
      if (const auto status = job.Run(); !status) throw std::runtime_error(status.error);
      char caption[128];
      std::snprintf(caption, sizeof caption, "front; (%.2f, %.2f, %.2f) m: %.3f mm, %u it.",
                    static_cast<double>(targets[i].x), static_cast<double>(targets[i].y), static_cast<double>(targets[i].z),
                    static_cast<double>(outcome.hand_error_m) * 1e3, outcome.iterations);
      const int column = static_cast<int>(i);
      const auto front = svg.panel(column, -0.75, 0.0, 0.55, 1.95, caption, 0);
      const auto side = svg.panel(column, -0.55, 0.0, 0.75, 1.95, "side (z / y)", 1);
      svg.polyline(front, {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}, {lo.x, lo.y}}, "#888", 1, "stroke-dasharray=\"4,3\"");
      svg.polyline(side, {{lo.z, lo.y}, {hi.z, lo.y}, {hi.z, hi.y}, {lo.z, hi.y}, {lo.z, lo.y}}, "#888", 1, "stroke-dasharray=\"4,3\"");
      const std::string colour = kPlaneColours[i % 6];
      stick_figure(svg, front, pose, false, colour);
      stick_figure(svg, side, pose, true, colour);
      svg.cross(front, targets[i].x, targets[i].y, "black");
      svg.cross(side, targets[i].z, targets[i].y, "black");
    }
    svg.write(dir / "reach_poses.svg");
  }
  std::cout << "wrote " << (dir / "reach_examples.svg").string() << ", " << (dir / "reach_grid.svg").string() << ", "
            << (dir / "reach_poses.svg").string() << "\n";
  return 0;
}

const interpose::cli::Registration eval_registration{
    "eval reach", "reach accuracy and speed over random targets (--json, --targets N, --seed S)", &run_eval};
const interpose::cli::Registration figures_registration{
    "figures reach", "SVG figures of the reach examples, grid and poses (--out DIR)", &run_figures};

}  // namespace
