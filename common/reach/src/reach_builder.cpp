#include "interpose/reach/reach_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "interpose/motion/kinematics.h"
#include "interpose/motion/math.h"
#include "interpose/reach/reach_query.h"
#include "interpose/reach/synthetic_actor.h"

namespace interpose::reach {

using motion::Quat;
using motion::Vec3;

namespace {

constexpr float kSecantTolerance = 2e-7f;  // metres; about float resolution of a site coordinate
constexpr int kSecantIterations = 12;
constexpr float kMaxExtrapolation = 0.5f;  // refinement may leave a bracket by this fraction of it
constexpr double kMaxCloudExtrapolation = 1.0;  // most negative barycentric weight during cloud refinement

std::string fmt(float v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", static_cast<double>(v));
  return buffer;
}
std::string fmt(const Vec3& v) { return "(" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + ")"; }

// Absolute pose as plain arrays (offline working form).
struct Frame {
  std::vector<Vec3> p;
  std::vector<Quat> q;
};

struct Site {
  std::size_t segment = 0;
  Vec3 offset{0.0f};
  Vec3 of(const Frame& f) const { return f.p[segment] + f.q[segment] * offset; }
  // Site of blend(a, b, u) without blending the other segments.
  Vec3 of_blend(const Frame& a, const Frame& b, float u) const {
    return motion::lerp(a.p[segment], b.p[segment], u) + motion::slerp(a.q[segment], b.q[segment], u) * offset;
  }
};

void blend(const Frame& a, const Frame& b, float u, Frame& out) {
  const std::size_t n = a.p.size();
  out.p.resize(n);
  out.q.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.p[i] = motion::lerp(a.p[i], b.p[i], u);
    out.q[i] = motion::slerp(a.q[i], b.q[i], u);
  }
}

// Secant iteration on the interpolation coefficient u so that coordinate `d`
// of site(blend(a, b, u)) equals `value`; starts from eq. 3.
float solve_coefficient(const Site& site, const Frame& a, const Frame& b, int d, float value) {
  const float va = site.of(a)[d];
  const float vb = site.of(b)[d];
  float u0 = 0.0f, f0 = va - value;
  float u1 = (value - va) / (vb - va);
  float f1 = site.of_blend(a, b, u1)[d] - value;
  for (int it = 0; it < kSecantIterations && std::fabs(f1) > kSecantTolerance; ++it) {
    const float denom = f1 - f0;
    if (denom == 0.0f) break;
    const float u2 = u1 - f1 * (u1 - u0) / denom;
    u0 = u1, f0 = f1, u1 = u2;
    f1 = site.of_blend(a, b, u1)[d] - value;
  }
  return u1;
}

// Index of the interval [v[i], v[i+1]] of an increasing sequence holding x;
// outside: the end interval if within kMaxExtrapolation of it and `extrapolate`,
// else -1.
int bracket(const std::vector<float>& v, float x, bool extrapolate) {
  const int n = static_cast<int>(v.size());
  for (int i = 0; i + 1 < n; ++i)
    if (x >= v[i] && x <= v[i + 1]) return i;
  if (!extrapolate) return -1;
  if (x < v[0] && v[0] - x <= kMaxExtrapolation * (v[1] - v[0])) return 0;
  if (x > v[n - 1] && x - v[n - 1] <= kMaxExtrapolation * (v[n - 1] - v[n - 2])) return n - 2;
  return -1;
}

struct Prepared {
  const motion::Skeleton* skeleton = nullptr;
  Site site;
  std::vector<Frame> frames;  // per example
  std::vector<Vec3> sites;    // per example, forward kinematics
};

std::optional<Prepared> prepare(const ReachExamples& examples, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<Prepared> {
    if (error) *error = "reach builder: " + why;
    return std::nullopt;
  };
  if (examples.skeleton == nullptr) return fail("examples have no skeleton");
  const motion::Skeleton& skeleton = *examples.skeleton;
  const auto site_index = skeleton.find_site(examples.site);
  if (!site_index) return fail("site '" + examples.site + "' is not a site of the skeleton");
  if (examples.examples.size() < 2) return fail("need at least 2 examples, got " + std::to_string(examples.examples.size()));
  Prepared prepared;
  prepared.skeleton = &skeleton;
  prepared.site.segment = static_cast<std::size_t>(skeleton.sites()[*site_index].segment);
  prepared.site.offset = skeleton.sites()[*site_index].offset;
  const std::size_t n = skeleton.segment_count();
  for (std::size_t e = 0; e < examples.examples.size(); ++e) {
    const Example& example = examples.examples[e];
    const std::string where = "example " + std::to_string(e) + ": ";
    if (example.skeleton != nullptr && example.skeleton != &skeleton && !(*example.skeleton == skeleton))
      return fail(where + "captured with a different skeleton than the set's");
    if (example.pose.segment_count() != n)
      return fail(where + "pose has " + std::to_string(example.pose.segment_count()) + " segments, skeleton has " +
                  std::to_string(n));
    Frame frame;
    frame.p.resize(n);
    frame.q.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      frame.p[i] = example.pose.position(i);
      frame.q[i] = example.pose.orientation(i);
      if (!motion::is_finite(frame.p[i]) || !motion::is_finite(frame.q[i]))
        return fail(where + "segment '" + skeleton.segment(i).name + "' has a non-finite value");
      if (!motion::is_unit(frame.q[i]))
        return fail(where + "segment '" + skeleton.segment(i).name + "' has a non-unit orientation (|q|^2 = " +
                    fmt(glm::dot(frame.q[i], frame.q[i])) + ")");
    }
    prepared.sites.push_back(prepared.site.of(frame));
    prepared.frames.push_back(std::move(frame));
  }
  return prepared;
}

// Fills `out` (nodes along one dimension) from a range [lo, hi] or checks explicit axes.
std::optional<motion::GridAxis> make_axis(float lo, float hi, float spacing, const std::optional<motion::GridAxis>& explicit_axis,
                                          const char* dimension, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<motion::GridAxis> {
    if (error) *error = "reach builder: " + std::string(dimension) + ": " + why;
    return std::nullopt;
  };
  if (explicit_axis) return *explicit_axis;  // bounding is checked node by node
  if (!(spacing > 0.0f) || !std::isfinite(spacing)) return fail("spacing must be finite and > 0");
  if (!(hi > lo)) return fail("the examples bound no common range (" + fmt(lo) + " .. " + fmt(hi) + ")");
  const auto intervals = static_cast<std::uint32_t>(std::floor((hi - lo) / spacing * (1.0f + 1e-6f)));
  if (intervals < 1)
    return fail("the bounded range " + fmt(lo) + " .. " + fmt(hi) + " m is shorter than the spacing " + fmt(spacing) + " m");
  motion::GridAxis axis;
  axis.spacing = spacing;
  axis.nodes = intervals + 1;
  axis.origin = lo + 0.5f * ((hi - lo) - spacing * static_cast<float>(intervals));
  return axis;
}

// ---------------------------------------------------------------------------
// Structured path.

class Structured {
 public:
  Structured(const Prepared& prepared, const ReachExamples& examples) : prep_(prepared), planes_(examples.planes) {}

  // Lines: >= 2 examples, site x strictly advancing in one direction. Fills
  // the line orders (increasing x) and x ranges.
  bool check_lines(std::string* error) {
    line_order_.resize(planes_.size());
    line_x_.resize(planes_.size());
    for (std::size_t k = 0; k < planes_.size(); ++k) {
      if (planes_[k].size() < 2) return fail(error, "plane " + std::to_string(k) + " has fewer than 2 lines");
      for (std::size_t j = 0; j < planes_[k].size(); ++j) {
        const auto& line = planes_[k][j];
        const std::string where = "plane " + std::to_string(k) + " line " + std::to_string(j);
        if (line.size() < 2) return fail(error, where + " has fewer than 2 examples");
        for (std::uint32_t e : line)
          if (e >= prep_.sites.size()) return fail(error, where + " refers to example " + std::to_string(e) + " which does not exist");
        const float direction = prep_.sites[line.back()].x - prep_.sites[line.front()].x;
        for (std::size_t i = 1; i < line.size(); ++i) {
          const float step = prep_.sites[line[i]].x - prep_.sites[line[i - 1]].x;
          if (!(step * direction > 0.0f) || std::fabs(step) < 1e-6f)
            return fail(error, "example " + std::to_string(line[i]) + " (" + where + ", sample " + std::to_string(i) +
                                   "): site x does not advance along the line (step " + fmt(step) +
                                   " m, line runs " + (direction >= 0.0f ? "+x" : "-x") + ")");
        }
        std::vector<std::uint32_t> order(line.begin(), line.end());
        if (direction < 0.0f) std::reverse(order.begin(), order.end());
        std::vector<float> xs;
        for (std::uint32_t e : order) xs.push_back(prep_.sites[e].x);
        line_order_[k].push_back(std::move(order));
        line_x_[k].push_back(std::move(xs));
      }
    }
    return true;
  }
  float x_lo() const {
    float lo = -std::numeric_limits<float>::max();
    for (const auto& plane : line_x_) for (const auto& xs : plane) lo = std::max(lo, xs.front());
    return lo;
  }
  float x_hi() const {
    float hi = std::numeric_limits<float>::max();
    for (const auto& plane : line_x_) for (const auto& xs : plane) hi = std::min(hi, xs.back());
    return hi;
  }
  std::string x_unbounded(float x) const {
    for (std::size_t k = 0; k < line_x_.size(); ++k)
      for (std::size_t j = 0; j < line_x_[k].size(); ++j)
        if (bracket(line_x_[k][j], x, false) < 0)
          return "plane " + std::to_string(k) + " line " + std::to_string(j) + " covers x " + fmt(line_x_[k][j].front()) +
                 " .. " + fmt(line_x_[k][j].back()) + " m";
    return {};
  }

  // Stage 1: pose on line j of plane k with site x == x.
  bool line_at(std::size_t k, std::size_t j, float x, bool extrapolate, Frame& out) const {
    const int i = bracket(line_x_[k][j], x, extrapolate);
    if (i < 0) return false;
    const Frame& a = prep_.frames[line_order_[k][j][i]];
    const Frame& b = prep_.frames[line_order_[k][j][i + 1]];
    blend(a, b, solve_coefficient(prep_.site, a, b, 0, x), out);
    return true;
  }
  // Cheap estimate of line j's site y at x (examples' site positions lerped).
  float line_y_estimate(std::size_t k, std::size_t j, float x) const {
    const auto& xs = line_x_[k][j];
    int i = bracket(xs, x, true);
    if (i < 0) i = x < xs.front() ? 0 : static_cast<int>(xs.size()) - 2;
    const float u = (x - xs[i]) / (xs[i + 1] - xs[i]);
    return (1.0f - u) * prep_.sites[line_order_[k][j][i]].y + u * prep_.sites[line_order_[k][j][i + 1]].y;
  }

  // Stage 2: pose in plane k with site (x, y) (y exact, x approximately).
  bool plane_at(std::size_t k, float x, float y, bool extrapolate, Frame& out) const {
    const std::size_t lines = line_x_[k].size();
    std::vector<float> estimate(lines);
    for (std::size_t j = 0; j < lines; ++j) estimate[j] = line_y_estimate(k, j, x);
    int j = bracket(estimate, y, true);
    if (j < 0) j = y < estimate.front() ? 0 : static_cast<int>(lines) - 2;
    Frame low, high;
    for (int attempt = 0; attempt < 3; ++attempt) {
      if (!line_at(k, j, x, extrapolate, low) || !line_at(k, j + 1, x, extrapolate, high)) return false;
      const float y0 = prep_.site.of(low).y, y1 = prep_.site.of(high).y;
      if (!(y1 > y0)) return false;
      if (y < y0 && j > 0) { --j; continue; }
      if (y > y1 && j + 2 < static_cast<int>(lines)) { ++j; continue; }
      const float span = y1 - y0;
      if (!extrapolate && (y < y0 - 1e-6f || y > y1 + 1e-6f)) return false;
      if (y < y0 - kMaxExtrapolation * span || y > y1 + kMaxExtrapolation * span) return false;
      blend(low, high, solve_coefficient(prep_.site, low, high, 1, y), out);
      return true;
    }
    return false;
  }

  // Checks lines are ordered by height at x and returns the y range all lines
  // of plane k bound there; empty string on success.
  std::string column_y_range(std::size_t k, float x, float* lo, float* hi) const {
    Frame f;
    float previous = -std::numeric_limits<float>::max();
    for (std::size_t j = 0; j < line_x_[k].size(); ++j) {
      line_at(k, j, x, false, f);
      const float y = prep_.site.of(f).y;
      if (!(y > previous))
        return "plane " + std::to_string(k) + ": line " + std::to_string(j) + " is not above line " +
               std::to_string(j - 1) + " at x = " + fmt(x) + " m (site y " + fmt(y) + " vs " + fmt(previous) + ")";
      if (j == 0) *lo = y;
      *hi = y;
      previous = y;
    }
    return {};
  }

  // Stage 3: pose with site (x, y, z) (z exact).
  bool volume_at(const Vec3& q, bool extrapolate, Frame& out, std::vector<Frame>& scratch, std::vector<float>& zs) const {
    const std::size_t planes = line_x_.size();
    scratch.resize(planes);
    zs.resize(planes);
    for (std::size_t k = 0; k < planes; ++k) {
      if (!plane_at(k, q.x, q.y, extrapolate, scratch[k])) return false;
      zs[k] = prep_.site.of(scratch[k]).z;
      if (k > 0 && !(zs[k] > zs[k - 1])) return false;
    }
    const int k = bracket(zs, q.z, extrapolate);
    if (k < 0) return false;
    blend(scratch[k], scratch[k + 1], solve_coefficient(prep_.site, scratch[k], scratch[k + 1], 2, q.z), out);
    return true;
  }

  std::size_t plane_count() const { return line_x_.size(); }
  const Prepared& prepared() const { return prep_; }

 private:
  static bool fail(std::string* error, const std::string& why) {
    if (error) *error = "reach builder: " + why;
    return false;
  }
  const Prepared& prep_;
  const std::vector<std::vector<std::vector<std::uint32_t>>>& planes_;
  std::vector<std::vector<std::vector<std::uint32_t>>> line_order_;  // [k][j] example indices, increasing x
  std::vector<std::vector<std::vector<float>>> line_x_;              // [k][j] site x, increasing
};

// ---------------------------------------------------------------------------
// Grid assembly, refinement and report (shared by both paths).

// Evaluates a pose for a site target; `extrapolate` is false for the first
// evaluation at the node (the node must be bounded) and true for refinement.
using Evaluate = std::function<bool(std::uint32_t node, const Vec3& q, bool extrapolate, Frame& out)>;

std::optional<ReachBuild> assemble(const Prepared& prep, const ReachExamples& examples, const ReachGridOptions& options,
                                   const motion::RegularGrid& grid, const Evaluate& evaluate, std::string* error) {
  const std::size_t n = prep.skeleton->segment_count();
  const std::size_t floats = motion::pose_float_count(n);
  ReachBuild build{motion::MotionGrid{.name = options.name,
                                      .parameter_names = {"hand_x_m", "hand_y_m", "hand_z_m"},
                                      .parameter_site = examples.site,
                                      .grid = grid,
                                      .kind = motion::MotionKind::kStaticPose,
                                      .sample_count = 1,
                                      .durations = std::vector<float>(grid.node_count(), 0.0f),
                                      .key_times = {},
                                      .cycle_displacements = {},
                                      .poses = {}},
                   {}};
  motion::MotionGrid& out = build.grid;
  out.poses.resize(static_cast<std::size_t>(grid.node_count()) * floats);
  const motion::Pose neutral(n);
  ReachBuildReport& report = build.report;
  report.node_residual_m.resize(grid.node_count());
  report.node_iterations.resize(grid.node_count());
  // Node poses optionally made exact for the skeleton (limb-length
  // conversion) before their site is measured, so refinement fits the pose
  // that is stored.
  motion::Pose scratch_pose(n);
  const auto evaluate_node = [&](std::uint32_t node, const Vec3& q, bool extrapolate, Frame& out_frame) {
    if (!evaluate(node, q, extrapolate, out_frame)) return false;
    if (!options.exact_limb_lengths) return true;
    for (std::size_t i = 0; i < n; ++i) {
      scratch_pose.set_position(i, out_frame.p[i]);
      scratch_pose.set_orientation(i, motion::normalize_or_identity(out_frame.q[i]));
    }
    if (!motion::LimbLengthJob{prep.skeleton, scratch_pose.view()}.Run()) return false;
    for (std::size_t i = 0; i < n; ++i) {
      out_frame.p[i] = scratch_pose.position(i);
      out_frame.q[i] = scratch_pose.orientation(i);
    }
    return true;
  };
  Frame frame;
  double residual_sum = 0.0;
  for (std::uint32_t node = 0; node < grid.node_count(); ++node) {
    std::array<float, 3> g_array{};
    grid.node_parameter(node, g_array);
    const Vec3 g(g_array[0], g_array[1], g_array[2]);
    if (!evaluate_node(node, g, false, frame)) {
      if (error) *error = "reach builder: grid node " + std::to_string(node) + " at " + fmt(g) + " m is not bounded by the examples";
      return std::nullopt;
    }
    // Newton on the query point with a Broyden-updated Jacobian (identity
    // first: each stage already fixes its own coordinate; updates kept while
    // det J stays in (0.2, 5)), step halved up to 3 times when it does not
    // reduce the residual. If even that fails, the Jacobian is re-estimated
    // once by forward differences (1 mm) and the iteration retried. The best
    // pose is kept.
    Vec3 residual = prep.site.of(frame) - g;
    Vec3 q = g;
    glm::mat3 jacobian(1.0f);
    bool differenced = false;
    std::uint32_t iterations = 0;
    Frame candidate;
    const auto difference_jacobian = [&]() {
      constexpr float kH = 1e-3f;
      glm::mat3 j(1.0f);
      for (int d = 0; d < 3; ++d) {
        Vec3 dq(0.0f);
        dq[d] = kH;
        if (!evaluate_node(node, q + dq, true, candidate)) {
          dq[d] = -kH;
          if (!evaluate_node(node, q + dq, true, candidate)) return false;
        }
        j[d] = (prep.site.of(candidate) - g - residual) / dq[d];  // column d
      }
      if (const float det = glm::determinant(j); !(det > 0.05f && det < 20.0f)) return false;
      jacobian = j;
      return true;
    };
    while (glm::length(residual) > options.tolerance_m && iterations < options.max_refine_iterations) {
      ++iterations;
      const Vec3 full_step = -(glm::inverse(jacobian) * residual);
      bool improved = false;
      for (float scale = 1.0f; scale >= 0.125f && !improved; scale *= 0.5f) {
        const Vec3 dq = scale * full_step;
        if (!evaluate_node(node, q + dq, true, candidate)) continue;
        const Vec3 r = prep.site.of(candidate) - g;
        if (!(glm::length(r) < glm::length(residual))) continue;
        const glm::mat3 updated = jacobian + glm::outerProduct((r - residual) - jacobian * dq, dq) / glm::dot(dq, dq);
        if (const float det = glm::determinant(updated); det > 0.2f && det < 5.0f) jacobian = updated;
        q += dq;
        residual = r;
        std::swap(frame, candidate);
        improved = true;
      }
      if (!improved) {
        if (differenced || !difference_jacobian()) break;  // no progress: keep the best
        differenced = true;
        --iterations;  // retry this iteration with the differenced Jacobian
      }
    }
    report.node_residual_m[node] = glm::length(residual);
    report.node_iterations[node] = iterations;
    report.max_residual_m = std::max(report.max_residual_m, report.node_residual_m[node]);
    residual_sum += report.node_residual_m[node];
    motion::PoseView view{out.poses.data() + static_cast<std::size_t>(node) * floats, n};
    std::copy(neutral.view().data, neutral.view().data + floats, view.data);
    for (std::size_t i = 0; i < n; ++i) {
      view.set_position(i, frame.p[i]);
      view.set_orientation(i, motion::normalize_or_identity(frame.q[i]));
    }
  }
  report.mean_residual_m = static_cast<float>(residual_sum / grid.node_count());
  report.grid_bytes = out.poses.size() * sizeof(float);

  // Accuracy with the run-time query at every cell centre.
  std::string space_error;
  const auto space = ReachSpace::Create(*prep.skeleton, out, &space_error);
  if (!space) {
    if (error) *error = "reach builder: " + space_error;
    return std::nullopt;
  }
  std::vector<float> errors;
  motion::Pose pose(n);
  for (std::uint32_t k = 0; k + 1 < grid.axis(2).nodes; ++k)
    for (std::uint32_t j = 0; j + 1 < grid.axis(1).nodes; ++j)
      for (std::uint32_t i = 0; i + 1 < grid.axis(0).nodes; ++i) {
        const Vec3 centre(grid.axis(0).origin + grid.axis(0).spacing * (static_cast<float>(i) + 0.5f),
                          grid.axis(1).origin + grid.axis(1).spacing * (static_cast<float>(j) + 0.5f),
                          grid.axis(2).origin + grid.axis(2).spacing * (static_cast<float>(k) + 0.5f));
        ReachOutcome outcome;
        const ReachJob job{&*space, centre, false, 0, 1e-4f, pose.view(), &outcome};
        if (job.Run()) errors.push_back(outcome.hand_error_m);
      }
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    report.accuracy.cell_centre_median_m = errors[errors.size() / 2];
    report.accuracy.cell_centre_p95_m = errors[std::min(errors.size() - 1, errors.size() * 95 / 100)];
    report.accuracy.cell_centre_max_m = errors.back();
  }
  return build;
}

std::optional<motion::RegularGrid> make_grid(const std::array<motion::GridAxis, 3>& axes, std::string* error) {
  std::string grid_error;
  auto grid = motion::RegularGrid::Create(axes, &grid_error);
  if (!grid && error) *error = "reach builder: " + grid_error;
  return grid;
}

// ---------------------------------------------------------------------------
// Unstructured path.

class Cloud {
 public:
  explicit Cloud(const Prepared& prepared) : prep_(prepared) {}

  struct Simplex {
    std::array<std::uint32_t, 4> vertex{};
  };

  // Barycentric weights of q in the tetrahedron; false when degenerate.
  bool weights(const Simplex& s, const Vec3& q, std::array<double, 4>& w) const {
    const glm::dvec3 a(prep_.sites[s.vertex[0]]);
    const glm::dvec3 e1 = glm::dvec3(prep_.sites[s.vertex[1]]) - a;
    const glm::dvec3 e2 = glm::dvec3(prep_.sites[s.vertex[2]]) - a;
    const glm::dvec3 e3 = glm::dvec3(prep_.sites[s.vertex[3]]) - a;
    const double det = glm::dot(e1, glm::cross(e2, e3));
    if (std::fabs(det) < 1e-12) return false;
    const glm::dvec3 r = glm::dvec3(q) - a;
    w[1] = glm::dot(r, glm::cross(e2, e3)) / det;
    w[2] = glm::dot(e1, glm::cross(r, e3)) / det;
    w[3] = glm::dot(e1, glm::cross(e2, r)) / det;
    w[0] = 1.0 - w[1] - w[2] - w[3];
    return true;
  }

  // Shape quality in (0, 1]: 1 for a regular tetrahedron, -> 0 for slivers
  // (6 sqrt 2 volume / rms edge^3).
  float quality(const Simplex& s) const {
    std::array<Vec3, 4> p{};
    for (int i = 0; i < 4; ++i) p[i] = prep_.sites[s.vertex[i]];
    const float volume = std::fabs(glm::dot(p[1] - p[0], glm::cross(p[2] - p[0], p[3] - p[0]))) / 6.0f;
    float edges = 0.0f;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edges += glm::dot(p[i] - p[j], p[i] - p[j]);
    const float rms = std::sqrt(edges / 6.0f);
    return rms > 0.0f ? std::min(1.0f, 6.0f * std::sqrt(2.0f) * volume / (rms * rms * rms)) : 0.0f;
  }

  // Iterative search for the bounding tetrahedron (see header).
  std::optional<Simplex> find(const Vec3& g) const {
    const std::size_t n = prep_.sites.size();
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::vector<float> distance(n);
    for (std::size_t e = 0; e < n; ++e) distance[e] = glm::length(prep_.sites[e] - g);
    for (std::size_t k : {std::size_t{8}, std::size_t{16}, std::size_t{32}}) {
      const std::size_t count = std::min(k, n);
      std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count), order.end(),
                        [&](std::uint32_t a, std::uint32_t b) { return distance[a] < distance[b] || (distance[a] == distance[b] && a < b); });
      std::optional<Simplex> best;
      float best_score = std::numeric_limits<float>::max();
      std::array<double, 4> w{};
      for (std::size_t a = 0; a < count; ++a)
        for (std::size_t b = a + 1; b < count; ++b)
          for (std::size_t c = b + 1; c < count; ++c)
            for (std::size_t d = c + 1; d < count; ++d) {
              const float reach = distance[order[a]] + distance[order[b]] + distance[order[c]] + distance[order[d]];
              if (reach >= best_score) continue;  // quality <= 1 only raises the score
              const Simplex s{{order[a], order[b], order[c], order[d]}};
              const float score = reach / std::max(quality(s), 1e-4f);
              if (score >= best_score) continue;
              if (!weights(s, g, w)) continue;
              if (w[0] < -1e-6 || w[1] < -1e-6 || w[2] < -1e-6 || w[3] < -1e-6) continue;
              best = s, best_score = score;
            }
      if (best) {
        // Heaviest vertices first: the chain's partial sums (w0 + w1, ...) then
        // stay far from 0, so the chain is well conditioned near g too.
        weights(*best, g, w);
        std::array<int, 4> idx{0, 1, 2, 3};
        std::sort(idx.begin(), idx.end(), [&](int a, int b) { return w[a] > w[b]; });
        Simplex ordered;
        for (int i = 0; i < 4; ++i) ordered.vertex[i] = best->vertex[idx[i]];
        return ordered;
      }
      if (count == n) break;
    }
    return std::nullopt;
  }

  // Pairwise chain a-b, then c, then d (positions: exactly barycentric).
  bool blend_at(const Simplex& s, const Vec3& q, bool extrapolate, Frame& out) const {
    std::array<double, 4> w{};
    if (!weights(s, q, w)) return false;
    for (double v : w)
      if (!extrapolate ? v < -1e-6 : v < -kMaxCloudExtrapolation) return false;
    const Frame& a = prep_.frames[s.vertex[0]];
    const Frame& b = prep_.frames[s.vertex[1]];
    const Frame& c = prep_.frames[s.vertex[2]];
    const Frame& d = prep_.frames[s.vertex[3]];
    const double ab = w[0] + w[1];
    const double abc = ab + w[2];
    Frame t1, t2;
    blend(a, b, std::fabs(ab) > 1e-9 ? static_cast<float>(w[1] / ab) : 0.5f, t1);
    blend(t1, c, std::fabs(abc) > 1e-9 ? static_cast<float>(w[2] / abc) : 0.5f, t2);
    blend(t2, d, static_cast<float>(w[3]), out);
    return true;
  }

 private:
  const Prepared& prep_;
};

}  // namespace

std::optional<ReachBuild> build_reach_grid(const ReachExamples& examples, const ReachGridOptions& options,
                                           std::string* error) {
  auto prepared = prepare(examples, error);
  if (!prepared) return std::nullopt;
  if (examples.planes.size() < 2) {
    if (error) *error = "reach builder: structured examples need at least 2 planes, got " + std::to_string(examples.planes.size()) +
                        " (use build_reach_grid_from_cloud for unstructured examples)";
    return std::nullopt;
  }
  Structured structured(*prepared, examples);
  if (!structured.check_lines(error)) return std::nullopt;

  // x: every line must bracket every node.
  const auto x_axis = make_axis(structured.x_lo(), structured.x_hi(), options.spacing[0],
                                options.axes ? std::optional((*options.axes)[0]) : std::nullopt, "x", error);
  if (!x_axis) return std::nullopt;
  for (std::uint32_t i = 0; i < x_axis->nodes; ++i) {
    const float x = x_axis->origin + x_axis->spacing * static_cast<float>(i);
    if (const std::string why = structured.x_unbounded(x); !why.empty()) {
      if (error) *error = "reach builder: grid cell at x = " + fmt(x) + " m is not bounded by the examples: " + why;
      return std::nullopt;
    }
  }
  // y: lines ordered by height at every column; common range.
  float y_lo = -std::numeric_limits<float>::max(), y_hi = std::numeric_limits<float>::max();
  for (std::size_t k = 0; k < structured.plane_count(); ++k)
    for (std::uint32_t i = 0; i < x_axis->nodes; ++i) {
      float lo = 0.0f, hi = 0.0f;
      const float x = x_axis->origin + x_axis->spacing * static_cast<float>(i);
      if (const std::string why = structured.column_y_range(k, x, &lo, &hi); !why.empty()) {
        if (error) *error = "reach builder: " + why;
        return std::nullopt;
      }
      y_lo = std::max(y_lo, lo), y_hi = std::min(y_hi, hi);
    }
  const auto y_axis = make_axis(y_lo, y_hi, options.spacing[1],
                                options.axes ? std::optional((*options.axes)[1]) : std::nullopt, "y", error);
  if (!y_axis) return std::nullopt;
  // z: planes ordered by depth at every (x, y) column; common range.
  float z_lo = -std::numeric_limits<float>::max(), z_hi = std::numeric_limits<float>::max();
  Frame frame;
  for (std::uint32_t j = 0; j < y_axis->nodes; ++j)
    for (std::uint32_t i = 0; i < x_axis->nodes; ++i) {
      const float x = x_axis->origin + x_axis->spacing * static_cast<float>(i);
      const float y = y_axis->origin + y_axis->spacing * static_cast<float>(j);
      float previous = -std::numeric_limits<float>::max();
      for (std::size_t k = 0; k < structured.plane_count(); ++k) {
        if (!structured.plane_at(k, x, y, false, frame)) {
          if (error) *error = "reach builder: grid cell at (x, y) = (" + fmt(x) + ", " + fmt(y) + ") m is not bounded by the lines of plane " + std::to_string(k);
          return std::nullopt;
        }
        const float z = prepared->site.of(frame).z;
        if (!(z > previous)) {
          if (error) *error = "reach builder: plane " + std::to_string(k) + " is not in front of plane " + std::to_string(k - 1) +
                              " at (x, y) = (" + fmt(x) + ", " + fmt(y) + ") m";
          return std::nullopt;
        }
        if (k == 0) z_lo = std::max(z_lo, z);
        previous = z;
      }
      z_hi = std::min(z_hi, previous);
    }
  const auto z_axis = make_axis(z_lo, z_hi, options.spacing[2],
                                options.axes ? std::optional((*options.axes)[2]) : std::nullopt, "z", error);
  if (!z_axis) return std::nullopt;
  const auto grid = make_grid({*x_axis, *y_axis, *z_axis}, error);
  if (!grid) return std::nullopt;

  std::vector<Frame> scratch;
  std::vector<float> zs;
  const Evaluate evaluate = [&](std::uint32_t, const Vec3& q, bool extrapolate, Frame& out) {
    return structured.volume_at(q, extrapolate, out, scratch, zs);
  };
  return assemble(*prepared, examples, options, *grid, evaluate, error);
}

std::optional<ReachBuild> build_reach_grid_from_cloud(const ReachExamples& examples, const ReachGridOptions& options,
                                                      std::string* error) {
  auto prepared = prepare(examples, error);
  if (!prepared) return std::nullopt;
  std::array<motion::GridAxis, 3> axes{};
  if (options.axes) {
    axes = *options.axes;
  } else {
    // Start from the sites' bounding box; the node search below rejects any
    // node the cloud does not bound, so callers pass axes for a partial box.
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const Vec3& s : prepared->sites) lo = glm::min(lo, s), hi = glm::max(hi, s);
    const char* names[3] = {"x", "y", "z"};
    for (int d = 0; d < 3; ++d) {
      // Shrink by one spacing each side: the convex hull of a cloud is smaller than its box.
      const auto axis = make_axis(lo[d] + options.spacing[d], hi[d] - options.spacing[d], options.spacing[d], std::nullopt, names[d], error);
      if (!axis) return std::nullopt;
      axes[d] = *axis;
    }
  }
  const auto grid = make_grid(axes, error);
  if (!grid) return std::nullopt;
  Cloud cloud(*prepared);
  std::vector<Cloud::Simplex> simplices(grid->node_count());
  const Evaluate evaluate = [&](std::uint32_t node, const Vec3& q, bool extrapolate, Frame& out) {
    if (!extrapolate) {
      const auto simplex = cloud.find(q);
      if (!simplex) return false;
      simplices[node] = *simplex;
    }
    // Refinement keeps the node's tetrahedron (a smooth map of q, even a little
    // outside it); switching tetrahedra would make the map jump.
    return cloud.blend_at(simplices[node], q, extrapolate, out);
  };
  return assemble(*prepared, examples, options, *grid, evaluate, error);
}

std::optional<motion::MotionGrid> build_example_grid(const ReachExamples& examples, std::string name, std::string* error) {
  auto prepared = prepare(examples, error);
  if (!prepared) return std::nullopt;
  const std::size_t n = prepared->skeleton->segment_count();
  const std::size_t floats = motion::pose_float_count(n);
  const std::array<motion::GridAxis, 1> axis{motion::GridAxis{0.0f, 1.0f, static_cast<std::uint32_t>(examples.examples.size())}};
  const auto grid = motion::RegularGrid::Create(axis, error);
  if (!grid) return std::nullopt;
  motion::MotionGrid out{.name = std::move(name),
                         .parameter_names = {"example_index"},
                         .parameter_site = examples.site,
                         .grid = *grid,
                         .kind = motion::MotionKind::kStaticPose,
                         .sample_count = 1,
                         .durations = std::vector<float>(examples.examples.size(), 0.0f),
                         .key_times = {},
                         .cycle_displacements = {},
                         .poses = {}};
  out.poses.reserve(examples.examples.size() * floats);
  for (const Example& e : examples.examples) {
    const auto f = e.pose.view().floats();
    out.poses.insert(out.poses.end(), f.begin(), f.end());
  }
  return out;
}

ReachBuild build_default_reach_grid() {
  std::string error;
  auto build = build_reach_grid(capture_reach_session(), ReachGridOptions{}, &error);
  if (!build) throw std::logic_error("default reach grid failed to build: " + error);
  return std::move(*build);
}

motion::MotionGrid build_default_example_grid() {
  std::string error;
  auto grid = build_example_grid(capture_reach_session(), "reach_examples", &error);
  if (!grid) throw std::logic_error("default reach example grid failed to build: " + error);
  return std::move(*grid);
}

}  // namespace interpose::reach
