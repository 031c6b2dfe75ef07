// `interpose figures motions --out DIR`: SVG figures in the spirit of the
// paper's Figs. 5-7, all synthesized on the default database (catalog):
//  - reach_motions.svg  Fig. 5a/5b: the 18 recorded reach motions (hand
//                       trajectories, goals), and synthesized reach motions to
//                       chosen points (hand trajectory, rest and key pose as
//                       stick figures, target), front and side views;
//  - helix.svg          Fig. 5c: a helix in reach and one partly out of reach:
//                       requested path and the hand's actual path (the "D");
//  - walk_cycles.svg    Fig. 6: walk cycles downhill / level / uphill, stick
//                       figures over one cycle from the "walk" grid;
//  - writing.svg        Fig. 7: a written word, hand path with pen-down in one
//                       colour and pen-up in another, and the writing figure.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "command.h"
#include "interpose/actions/path_motion.h"
#include "interpose/actions/reach_motion.h"
#include "interpose/catalog/default_database.h"
#include "interpose/motion/tracker_figure.h"
#include "interpose/synthesis/motion_synthesis.h"

namespace po = boost::program_options;

namespace {

using namespace interpose;
using motion::Vec3;
using Point = std::pair<double, double>;

// A picture of rows x columns square panels, each mapping a world rectangle
// (horizontal h, vertical v; metres) into the panel.
class Figure {
 public:
  struct Panel {
    double h0, v0, h1, v1, left, top;
    int id;  // clip path: drawing stays inside the panel
  };
  Figure(const std::string& title, int columns, int rows, double size = 380) : size_(size) {
    svg_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << columns * (size + kGap) + kGap << "\" height=\""
         << rows * (size + 2 * kGap) + kHead << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
         << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" << kGap << "\" y=\"22\" font-size=\"15\">"
         << title << "</text>\n";
  }
  Panel panel(int column, int row, double h0, double v0, double h1, double v1, const std::string& caption) {
    const double w = h1 - h0, h = v1 - v0, s = std::max(w, h);
    Panel p{h0 - (s - w) / 2, v0 - (s - h) / 2, h0 - (s - w) / 2 + s, v0 - (s - h) / 2 + s,
            kGap + column * (size_ + kGap), kHead + row * (size_ + 2 * kGap), panels_++};
    svg_ << "<clipPath id=\"panel" << p.id << "\"><rect x=\"" << p.left << "\" y=\"" << p.top << "\" width=\"" << size_
         << "\" height=\"" << size_ << "\"/></clipPath>\n";
    svg_ << "<rect x=\"" << p.left << "\" y=\"" << p.top << "\" width=\"" << size_ << "\" height=\"" << size_
         << "\" fill=\"none\" stroke=\"#aaa\"/>\n<text x=\"" << p.left << "\" y=\"" << p.top + size_ + 16 << "\">"
         << caption << "</text>\n";
    return p;
  }
  Point map(const Panel& p, Point world) const {
    return {p.left + (world.first - p.h0) / (p.h1 - p.h0) * size_,
            p.top + (1.0 - (world.second - p.v0) / (p.v1 - p.v0)) * size_};
  }
  void polyline(const Panel& p, const std::vector<Point>& points, const std::string& colour, double width,
                const std::string& extra = "") {
    if (points.size() < 2) return;
    svg_ << "<polyline clip-path=\"url(#panel" << p.id << ")\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width
         << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\" " << extra << " points=\"";
    for (const Point& w : points) {
      const auto [x, y] = map(p, w);
      svg_ << x << "," << y << " ";
    }
    svg_ << "\"/>\n";
  }
  void dot(const Panel& p, Point w, double r, const std::string& colour) {
    const auto [x, y] = map(p, w);
    svg_ << "<circle clip-path=\"url(#panel" << p.id << ")\" cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\"" << colour << "\"/>\n";
  }
  void cross(const Panel& p, Point w, const std::string& colour) {
    const auto [x, y] = map(p, w);
    svg_ << "<path d=\"M" << x - 5 << "," << y - 5 << " L" << x + 5 << "," << y + 5 << " M" << x - 5 << "," << y + 5
         << " L" << x + 5 << "," << y - 5 << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n";
  }
  void label(const Panel& p, Point w, const std::string& text, const std::string& colour) {
    const auto [x, y] = map(p, w);
    svg_ << "<text x=\"" << x << "\" y=\"" << y << "\" fill=\"" << colour << "\">" << text << "</text>\n";
  }
  void save(const std::filesystem::path& path) const {
    std::ofstream out(path);
    out << svg_.str() << "</svg>\n";
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }

 private:
  static constexpr double kGap = 28, kHead = 36;
  double size_;
  int panels_ = 0;
  std::ostringstream svg_;
};

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};

using Projection = Point (*)(const Vec3&);
Point front(const Vec3& v) { return {v.x, v.y}; }     // seen from the front (figure's left on the right)
Point side(const Vec3& v) { return {v.z, v.y}; }      // seen from its right side, forward to the right
Point behind(const Vec3& v) { return {-v.x, v.y}; }   // seen from behind (figure's right on the right)

Vec3 site(motion::PoseConstView pose, const char* name) {
  const auto& skeleton = motion::tracker_figure();
  const motion::SiteDef& s = skeleton.sites()[*skeleton.find_site(name)];
  return motion::transform_point(pose, static_cast<std::size_t>(s.segment), s.offset);
}

void stick_figure(Figure& fig, const Figure::Panel& p, motion::PoseConstView pose, Projection project,
                  const std::string& colour, double width = 2.5, const Vec3& offset = Vec3(0.0f)) {
  namespace tr = motion::tracker;
  const auto& skeleton = motion::tracker_figure();
  auto attach = [&](std::size_t segment) {
    return motion::transform_point(pose, static_cast<std::size_t>(skeleton.segment(segment).parent),
                                   skeleton.segment(segment).attach);
  };
  auto bone = [&](const Vec3& a, const Vec3& b) { fig.polyline(p, {project(a + offset), project(b + offset)}, colour, width); };
  const Vec3 hips = pose.position(tr::kHips), chest = pose.position(tr::kChest);
  bone(attach(tr::kLeftLowerLeg), attach(tr::kRightLowerLeg));
  bone(hips, chest);
  bone(attach(tr::kLeftLowerArm), attach(tr::kRightLowerArm));
  bone(chest, site(pose, "head"));
  for (std::size_t limb : {tr::kLeftLowerArm, tr::kRightLowerArm, tr::kLeftLowerLeg, tr::kRightLowerLeg})
    bone(attach(limb), pose.position(limb));
  bone(pose.position(tr::kLeftLowerArm), site(pose, "left_hand"));
  bone(pose.position(tr::kRightLowerArm), site(pose, "right_hand"));
  bone(pose.position(tr::kLeftLowerLeg), site(pose, "left_foot"));
  bone(pose.position(tr::kRightLowerLeg), site(pose, "right_foot"));
  fig.dot(p, project(site(pose, "head") + offset), 6, colour);
}

void box(Figure& fig, const Figure::Panel& p, const Vec3& lo, const Vec3& hi, Projection project) {
  const Point a = project(lo), b = project(hi);
  fig.polyline(p, {{a.first, a.second}, {b.first, a.second}, {b.first, b.second}, {a.first, b.second}, {a.first, a.second}},
               "#888", 1, "stroke-dasharray=\"4,3\"");
}

struct Context {
  motion::Database database;
  actions::ReachMotionSpace motion_space;
  reach::ReachSpace reach_space;
};

void reach_figure(const Context& c, const std::filesystem::path& dir) {
  const motion::MotionGrid& grid = *c.motion_space.grid;
  const std::size_t floats = c.database.floats_per_pose();
  Figure fig("Fig. 5a/5b: reach motions: 18 recorded (left), synthesized (right)", 2, 2);
  const auto f0 = fig.panel(0, 0, -0.65, 0.0, 0.45, 1.9, "recorded: front (x / y), hand trajectories, goals");
  const auto s0 = fig.panel(0, 1, -0.45, 0.0, 0.65, 1.9, "recorded: side (z / y)");
  for (std::uint32_t node = 0; node < grid.grid.node_count(); ++node) {
    std::vector<Point> fr, sd;
    for (std::uint32_t k = 0; k < grid.sample_count; ++k) {
      const motion::PoseConstView pose{grid.poses.data() + (node * grid.sample_count + k) * floats, 6};
      const Vec3 h = site(pose, "right_hand");
      fr.push_back(front(h)), sd.push_back(side(h));
    }
    const std::string colour = kColours[node / 9 % 7];
    fig.polyline(f0, fr, colour, 1);
    fig.polyline(s0, sd, colour, 1);
    std::array<float, 3> g{};
    grid.grid.node_parameter(node, g);
    fig.dot(f0, front({g[0], g[1], g[2]}), 3.5, colour);
    fig.dot(s0, side({g[0], g[1], g[2]}), 3.5, colour);
  }
  stick_figure(fig, f0, motion::PoseConstView{grid.poses.data(), 6}, front, "#bbb", 2);
  stick_figure(fig, s0, motion::PoseConstView{grid.poses.data(), 6}, side, "#bbb", 2);

  const std::vector<Vec3> targets{{-0.30f, 1.05f, 0.40f}, {-0.10f, 1.38f, 0.33f}, {-0.05f, 1.10f, 0.42f}};
  const auto f1 = fig.panel(1, 0, -0.65, 0.0, 0.45, 1.9, "synthesized: front; crosses = targets");
  const auto s1 = fig.panel(1, 1, -0.45, 0.0, 0.65, 1.9, "synthesized: side");
  box(fig, f1, c.motion_space.lower(), c.motion_space.upper(), front);
  box(fig, s1, c.motion_space.lower(), c.motion_space.upper(), side);
  motion::Pose pose(6), key(6);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    actions::ReachMotionPlan plan;
    if (const auto s = actions::ReachMotionPlanJob{&c.motion_space, targets[i], {}, key.view(), &plan}.Run(); !s)
      throw std::runtime_error(s.error);
    std::vector<Point> fr, sd;
    for (double t = 0.0; t <= plan.duration_seconds; t += 1.0 / 60.0) {
      if (const auto s = actions::ReachMotionFrameJob{&plan, t, pose.view()}.Run(); !s) throw std::runtime_error(s.error);
      const Vec3 h = site(pose, "right_hand");
      fr.push_back(front(h)), sd.push_back(side(h));
    }
    const std::string colour = kColours[i];
    if (i == 0) {
      if (const auto s = actions::ReachMotionFrameJob{&plan, 0.0, pose.view()}.Run(); !s) throw std::runtime_error(s.error);
      stick_figure(fig, f1, pose, front, "#bbb", 2);
      stick_figure(fig, s1, pose, side, "#bbb", 2);
    }
    stick_figure(fig, f1, key, front, colour, 2);
    stick_figure(fig, s1, key, side, colour, 2);
    fig.polyline(f1, fr, colour, 1.5, "stroke-dasharray=\"3,2\"");
    fig.polyline(s1, sd, colour, 1.5, "stroke-dasharray=\"3,2\"");
    fig.cross(f1, front(targets[i]), "black");
    fig.cross(s1, side(targets[i]), "black");
    char text[96];
    std::snprintf(text, sizeof text, "%.2f s, key error %.3f mm (direct %.1f)", plan.duration_seconds,
                  static_cast<double>(plan.key_error_m) * 1e3, static_cast<double>(plan.direct_error_m) * 1e3);
    fig.label(f1, {-0.62, 0.3 - 0.08 * static_cast<double>(i)}, text, colour);
  }
  fig.save(dir / "reach_motions.svg");
}

void helix_figure(const Context& c, const std::filesystem::path& dir) {
  actions::Helix in_reach;
  in_reach.centre = Vec3(-0.22f, 1.2f, 0.37f);
  in_reach.radius = 0.12f;
  in_reach.pitch = 0.04f;
  in_reach.turns = 2.0f;
  actions::Helix partly_out;
  partly_out.centre = Vec3(-0.42f, 1.25f, 0.40f);
  partly_out.radius = 0.18f;
  partly_out.pitch = 0.03f;
  partly_out.turns = 1.5f;
  Figure fig("Fig. 5c: helical path (grey: requested; colour: hand; box: reach grid)", 2, 2);
  int column = 0;
  for (const actions::Helix& helix : {in_reach, partly_out}) {
    actions::PathMotionPlan plan;
    motion::Pose scratch(6), pose(6);
    if (const auto s = actions::HelixPlanJob{&c.motion_space, helix, {}, scratch.view(), &plan}.Run(); !s)
      throw std::runtime_error(s.error);
    std::vector<Point> wanted_f, wanted_s, hand_f, hand_s;
    for (int k = 0; k <= 400; ++k) {
      const Vec3 p = helix.point(k / 400.0);
      wanted_f.push_back(front(p)), wanted_s.push_back(side(p));
    }
    double max_error = 0.0, sum = 0.0;
    std::size_t on_path = 0, outside = 0;
    for (double t = 0.0; t <= plan.duration_seconds; t += 1.0 / 60.0) {
      actions::PathFrameInfo info;
      if (const auto s = actions::HelixFrameJob{&plan, &c.reach_space, helix, t, pose.view(), scratch.view(), &info}.Run(); !s)
        throw std::runtime_error(s.error);
      hand_f.push_back(front(info.hand)), hand_s.push_back(side(info.hand));
      if (info.phase == actions::PathPhase::kPath) {
        ++on_path;
        outside += info.outside_mask ? 1 : 0;
        max_error = std::max<double>(max_error, info.error_m);
        sum += info.error_m;
      }
    }
    char caption[160];
    std::snprintf(caption, sizeof caption, "front: departs max %.1f mm, mean %.1f mm; %.0f%% outside",
                  max_error * 1e3, sum / static_cast<double>(std::max<std::size_t>(on_path, 1)) * 1e3,
                  100.0 * static_cast<double>(outside) / static_cast<double>(std::max<std::size_t>(on_path, 1)));
    const auto f = fig.panel(column, 0, -0.75, 0.0, 0.45, 1.85, caption);
    const auto s = fig.panel(column, 1, -0.45, 0.0, 0.75, 1.85, "side (z / y)");
    box(fig, f, c.reach_space.lower(), c.reach_space.upper(), front);
    box(fig, s, c.reach_space.lower(), c.reach_space.upper(), side);
    fig.polyline(f, wanted_f, "#999", 1.5, "stroke-dasharray=\"5,3\"");
    fig.polyline(s, wanted_s, "#999", 1.5, "stroke-dasharray=\"5,3\"");
    fig.polyline(f, hand_f, kColours[column], 1.6);
    fig.polyline(s, hand_s, kColours[column], 1.6);
    if (const auto st = actions::HelixFrameJob{&plan, &c.reach_space, helix, plan.path_start_seconds + 0.3 * plan.path_seconds,
                                               pose.view(), scratch.view(), nullptr}.Run();
        !st)
      throw std::runtime_error(st.error);
    stick_figure(fig, f, pose, front, "#555", 1.5);
    stick_figure(fig, s, pose, side, "#555", 1.5);
    ++column;
  }
  fig.save(dir / "helix.svg");
}

void walk_figure(const Context& c, const std::filesystem::path& dir) {
  const auto grid_index = c.database.find_grid_index(catalog::kWalkGrid);
  if (!grid_index) throw std::runtime_error("default database has no 'walk' grid");
  Figure fig("Fig. 6: walk cycle downhill / level / uphill (side view, 8 poses per cycle)", 3, 1, 360);
  int column = 0;
  for (float slope : {-12.0f, 0.0f, 12.0f}) {
    synthesis::MotionWindow window;
    if (const auto s = synthesis::MotionWindow::Compute(c.database, *grid_index, {&slope, 1}, &window); !s)
      throw std::runtime_error(s.error);
    char caption[128];
    std::snprintf(caption, sizeof caption, "slope %+.0f deg: cycle %.3f s, advance %.2f m", static_cast<double>(slope),
                  static_cast<double>(window.duration), static_cast<double>(glm::length(window.cycle_displacement)));
    const auto p = fig.panel(column, 0, -0.4, -0.4, 1.4, 2.0, caption);
    const double grade = std::tan(static_cast<double>(slope) * 3.14159265358979 / 180.0);
    fig.polyline(p, {{-0.4, 0.05 - 0.4 * grade}, {1.4, 0.05 + 1.4 * grade}}, "#8c564b", 2);
    motion::Pose pose(6);
    std::vector<Point> foot;
    for (int k = 0; k <= 64; ++k) {
      if (const auto s = synthesis::MotionPhaseJob{&window, k / 64.0 * 0.999, pose.view()}.Run(); !s)
        throw std::runtime_error(s.error);
      foot.push_back(side(site(pose, "right_foot")));
    }
    fig.polyline(p, foot, "#d62728", 1, "stroke-dasharray=\"2,2\"");
    for (int k = 0; k < 8; ++k) {
      if (const auto s = synthesis::MotionPhaseJob{&window, k / 8.0, pose.view()}.Run(); !s) throw std::runtime_error(s.error);
      stick_figure(fig, p, pose, side, kColours[column], 1.4);
    }
    ++column;
  }
  fig.save(dir / "walk_cycles.svg");
}

void writing_figure(const Context& c, const std::filesystem::path& dir) {
  writing::Board board;
  board.origin = Vec3(-0.02f, 1.12f, 0.42f);
  board.right = Vec3(-1.0f, 0.0f, 0.0f);
  board.up = Vec3(0.0f, 1.0f, 0.0f);
  writing::LayoutOptions layout;
  layout.letter_height = 0.07f;
  std::string error;
  const auto path = writing::layout_text("HELLO", board, layout, &error);
  if (!path) throw std::runtime_error(error);
  actions::PathMotionPlan plan;
  motion::Pose scratch(6), pose(6);
  if (const auto s = actions::WritingPlanJob{&c.motion_space, &*path, {}, scratch.view(), &plan}.Run(); !s)
    throw std::runtime_error(s.error);
  Figure fig("Fig. 7: chalkboard writing, from behind (blue: pen down; orange: pen up)", 2, 1, 420);
  const auto whole = fig.panel(0, 0, -0.6, 0.0, 0.6, 1.9, "the figure writing (pose mid-text)");
  const auto close = fig.panel(1, 0, -0.02, 1.03, 0.33, 1.27, "hand path close up");
  std::vector<Point> segment;
  bool segment_pen = false;
  double pen_max = 0.0;
  auto flush = [&](const Figure::Panel& p) {
    fig.polyline(p, segment, segment_pen ? "#1f77b4" : "#ff7f0e", segment_pen ? 2.5 : 1.2);
  };
  for (const auto* p : {&whole, &close}) {
    segment.clear();
    for (double t = 0.0; t <= plan.duration_seconds; t += 1.0 / 120.0) {
      actions::PathFrameInfo info;
      if (const auto s = actions::WritingFrameJob{&plan, &c.reach_space, &*path, t, pose.view(), scratch.view(), &info}.Run(); !s)
        throw std::runtime_error(s.error);
      const bool pen = info.phase == actions::PathPhase::kPath && info.pen_down;
      if (pen) pen_max = std::max<double>(pen_max, info.error_m);
      if (!segment.empty() && pen != segment_pen) {
        const Point last = segment.back();
        flush(*p);
        segment = {last};
      }
      segment_pen = pen;
      segment.push_back(behind(info.hand));
    }
    flush(*p);
  }
  if (const auto s = actions::WritingFrameJob{&plan, &c.reach_space, &*path, plan.path_start_seconds + 0.55 * plan.path_seconds,
                                              pose.view(), scratch.view(), nullptr}.Run();
      !s)
    throw std::runtime_error(s.error);
  stick_figure(fig, whole, pose, behind, "#555", 2);
  char text[96];
  std::snprintf(text, sizeof text, "\"HELLO\", %.2f s of writing; pen-down hand error max %.3f mm", plan.path_seconds,
                pen_max * 1e3);
  fig.label(close, {0.0, 1.05}, text, "#333");
  fig.save(dir / "writing.svg");
}

int run_figures_motions(const std::vector<std::string>& args) {
  po::options_description options("interpose figures motions");
  std::string out;
  options.add_options()("out", po::value(&out)->required(), "output directory (created if missing)");
  if (!interpose::cli::parse_arguments(args, options)) return 0;
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::string error;
  auto db = catalog::build_default_database(nullptr, &error);
  if (!db) throw std::runtime_error(error);
  auto context = std::make_unique<Context>(Context{std::move(*db), {}, {}});
  auto ms = actions::ReachMotionSpace::Create(context->database, catalog::kReachMotionGrid, &error);
  if (!ms) throw std::runtime_error(error);
  context->motion_space = *ms;
  auto rs = reach::ReachSpace::Create(context->database.skeleton(), *context->database.find_grid(catalog::kReachGrid), &error);
  if (!rs) throw std::runtime_error(error);
  context->reach_space = *rs;
  reach_figure(*context, dir);
  helix_figure(*context, dir);
  walk_figure(*context, dir);
  writing_figure(*context, dir);
  std::cout << "wrote reach_motions.svg, helix.svg, walk_cycles.svg, writing.svg to " << dir.string() << "\n";
  return 0;
}

const interpose::cli::Registration reg{"figures motions",
                                       "SVG figures in the spirit of Figs. 5-7: reach motions, helix, walk cycles, writing",
                                       &run_figures_motions};

}  // namespace
