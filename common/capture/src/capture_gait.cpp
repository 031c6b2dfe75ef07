#include "interpose/capture/capture_gait.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_window.h"

namespace interpose::capture {

namespace {

using motion::Quat;
using motion::Vec3;

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string parent_name(const motion::Skeleton& s, std::size_t i) {
  const int p = s.segment(i).parent;
  return p < 0 ? std::string() : s.segment(static_cast<std::size_t>(p)).name;
}

// Maps take segment indices onto the reference's: order[k] = take segment for
// reference segment k. Fails naming the joint when the hierarchies differ.
bool match_skeleton(const motion::Skeleton& ref, const CaptureClip& take, float tolerance,
                    std::vector<std::size_t>* order, std::vector<std::string>* notes, std::string* error) {
  const motion::Skeleton& s = take.skeleton;
  if (s.segment_count() != ref.segment_count()) {
    *error = take.file + ": skeleton has " + std::to_string(s.segment_count()) + " joints, the first take's " +
             std::to_string(ref.segment_count()) + "; takes of one grid must share a skeleton";
    return false;
  }
  order->assign(ref.segment_count(), 0);
  bool permuted = false;
  double worst = 0.0;
  std::string worst_joint;
  for (std::size_t k = 0; k < ref.segment_count(); ++k) {
    const std::string& name = ref.segment(k).name;
    const auto i = s.find_segment(name);
    if (!i) {
      *error = take.file + ": has no joint '" + name + "' (the first take has); takes of one grid must share a skeleton";
      return false;
    }
    if (parent_name(s, *i) != parent_name(ref, k)) {
      *error = take.file + ": joint '" + name + "' has parent '" + parent_name(s, *i) + "', in the first take '" +
               parent_name(ref, k) + "'; takes of one grid must share a skeleton";
      return false;
    }
    (*order)[k] = *i;
    permuted |= *i != k;
    const double d = glm::length(s.rest_translation(*i) - ref.rest_translation(k));
    if (d > worst) worst = d, worst_joint = name;
  }
  if (worst > tolerance) {
    *error = take.file + ": joint '" + worst_joint + "' rest translation differs from the first take's by " +
             std::to_string(worst) + " m (tolerance " + std::to_string(tolerance) + " m)";
    return false;
  }
  if (permuted) notes->push_back(take.file + ": joints listed in another order; reordered to the first take's");
  if (worst > 0.0)
    notes->push_back(take.file + ": largest rest translation difference from the first take " + std::to_string(worst) +
                     " m ('" + worst_joint + "')");
  return true;
}

motions::Clip reorder(const motions::Clip& clip, const std::vector<std::size_t>& order) {
  motions::Clip out;
  out.name = clip.name;
  out.segment_count = clip.segment_count;
  out.frame_rate_hz = clip.frame_rate_hz;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const motion::PoseConstView src = clip.frame(f);
    const motion::PoseView dst = out.append_frame();
    for (std::size_t k = 0; k < order.size(); ++k) {
      dst.set_position(k, src.position(order[k]));
      dst.set_orientation(k, src.orientation(order[k]));
    }
  }
  return out;
}

void rotate_about_vertical(motions::Clip& clip, double angle) {
  const Quat q = glm::angleAxis(static_cast<float>(angle), Vec3(0.0f, 1.0f, 0.0f));
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const motion::PoseView pose = clip.frame(f);
    for (std::size_t s = 0; s < clip.segment_count; ++s) {
      pose.set_position(s, q * pose.position(s));
      pose.set_orientation(s, glm::normalize(q * pose.orientation(s)));
    }
  }
}

}  // namespace

void turn_heading(motions::Clip& clip, double rate_rad_s, double reference_seconds) {
  const std::size_t n = clip.frame_count();
  if (n == 0 || rate_rad_s == 0.0) return;
  const Vec3 up(0.0f, 1.0f, 0.0f);
  auto angle = [&](double frame) { return rate_rad_s * (frame / clip.frame_rate_hz - reference_seconds); };
  Vec3 previous_root = clip.frame(0).position(0);
  Vec3 new_root = previous_root;
  for (std::size_t f = 0; f < n; ++f) {
    const motion::PoseView pose = clip.frame(f);
    const Vec3 root = pose.position(0);
    if (f > 0) {
      // The root's own horizontal step, turned by the heading change at mid-step.
      Vec3 step = root - previous_root;
      const float dy = step.y;
      step.y = 0.0f;
      step = glm::angleAxis(static_cast<float>(angle(static_cast<double>(f) - 0.5)), up) * step;
      new_root += Vec3(step.x, dy, step.z);
    }
    previous_root = root;
    const Quat q = glm::angleAxis(static_cast<float>(angle(static_cast<double>(f))), up);
    for (std::size_t s = 0; s < clip.segment_count; ++s) {
      pose.set_position(s, new_root + q * (pose.position(s) - root));
      pose.set_orientation(s, glm::normalize(q * pose.orientation(s)));
    }
  }
}

const char* gait_family_name(GaitFamily family) {
  switch (family) {
    case GaitFamily::kSpeed: return "speed";
    case GaitFamily::kTurn: return "turn";
    case GaitFamily::kSlope: return "slope";
  }
  return "?";
}

const char* gait_parameter_name(GaitFamily family) {
  switch (family) {
    case GaitFamily::kSpeed: return "speed_m_s";
    case GaitFamily::kTurn: return "turn_rate_deg_s";
    case GaitFamily::kSlope: return "slope_deg";
  }
  return "?";
}

const char* gait_grid_name(GaitFamily family) {
  switch (family) {
    case GaitFamily::kSpeed: return "walk_speed";
    case GaitFamily::kTurn: return "walk_turn";
    case GaitFamily::kSlope: return "walk_slope";
  }
  return "?";
}

std::optional<GaitFamily> parse_gait_family(const std::string& text) {
  if (text == "speed") return GaitFamily::kSpeed;
  if (text == "turn") return GaitFamily::kTurn;
  if (text == "slope") return GaitFamily::kSlope;
  return std::nullopt;
}

float family_parameter(GaitFamily family, const ClipAnalysis& analysis) {
  switch (family) {
    case GaitFamily::kSpeed: return static_cast<float>(analysis.speed_m_s);
    case GaitFamily::kTurn: return static_cast<float>(analysis.turn_rate_deg_s);
    case GaitFamily::kSlope: return static_cast<float>(analysis.slope_deg);
  }
  return 0.0f;
}

float cycle_family_parameter(GaitFamily family, const motions::CycleMotion& cycle) {
  const Vec3 d = cycle.displacement;
  const double horizontal = std::hypot(static_cast<double>(d.x), static_cast<double>(d.z));
  const double duration = cycle.duration;
  switch (family) {
    case GaitFamily::kSpeed: return duration > 0.0 ? static_cast<float>(horizontal / duration) : 0.0f;
    case GaitFamily::kTurn: {
      const Quat& q = cycle.rotation;  // yaw about +y
      const double yaw = 2.0 * std::atan2(static_cast<double>(q.y), static_cast<double>(q.w));
      return duration > 0.0 ? static_cast<float>(std::remainder(yaw, 2.0 * std::numbers::pi) * kDeg / duration) : 0.0f;
    }
    case GaitFamily::kSlope: return static_cast<float>(std::atan2(static_cast<double>(d.y), horizontal) * kDeg);
  }
  return 0.0f;
}

std::optional<motion::Database> build_capture_gait(GaitFamily family, std::span<const CaptureClip> takes,
                                                   const CaptureGaitOptions& options, CaptureGaitReport* report,
                                                   std::string* error) {
  const std::string grid_name = gait_grid_name(family);
  auto failed = [&](const std::string& why) -> std::optional<motion::Database> {
    if (error) *error = "gait by " + std::string(gait_family_name(family)) + ": " + why;
    return std::nullopt;
  };
  if (takes.size() < 2) return failed("needs at least 2 takes, has " + std::to_string(takes.size()));
  CaptureGaitReport local;
  local.family = family;
  const motion::Skeleton& ref = takes[0].skeleton;
  motions::CycleOptions cycle_options;
  cycle_options.left_foot = takes[0].feet.left;
  cycle_options.right_foot = takes[0].feet.right;
  cycle_options.contact_speed_fraction = options.analysis.contact_speed_fraction;
  cycle_options.blend_fraction = options.blend_fraction;

  std::vector<motions::Clip> prepared;
  prepared.reserve(takes.size());
  for (const CaptureClip& take : takes) {
    std::vector<std::size_t> order;
    std::string why;
    if (!match_skeleton(ref, take, options.bone_tolerance_m, &order, &local.notes, &why)) return failed(why);
    if (take.feet.left != cycle_options.left_foot || take.feet.right != cycle_options.right_foot)
      return failed(take.file + ": feet '" + take.feet.left + "' / '" + take.feet.right + "' differ from the first take's");
    CaptureClipReport r;
    r.file = take.file;
    r.analysis = analyze_clip(take, options.analysis);
    if (r.analysis.rejected) return failed("rejected take: " + r.analysis.reject_reason);
    r.source_frames = r.analysis.source_frames;
    r.first_frame = r.analysis.first_frame;
    r.last_frame = r.analysis.last_frame;
    for (const ClipIssue& issue : r.analysis.issues)
      if (issue.trimmed) r.trims.push_back(issue.message);
    r.take_parameter = family_parameter(family, r.analysis);
    motions::Clip section = reorder(walking_section(take, r.analysis), order);
    if (family == GaitFamily::kTurn && options.straighten_turns) {
      // Straighten the walk (see the header): heading frozen at mid-section.
      turn_heading(section, -r.analysis.turn_rate_deg_s / kDeg, 0.5 * section.duration());
      r.straightened_deg_s = r.analysis.turn_rate_deg_s;
    }
    const auto cycle = motions::cut_cycle(ref, section, cycle_options, 0, &why);
    if (!cycle) return failed(take.file + ": " + why);
    // The label: this cycle's own figure (plus the turn removed by straightening).
    r.parameter = cycle_family_parameter(family, *cycle) + static_cast<float>(r.straightened_deg_s);
    const Vec3 d = cycle->displacement;
    const double heading = std::atan2(static_cast<double>(d.x), static_cast<double>(d.z));
    rotate_about_vertical(section, -heading);
    r.heading_aligned_deg = -heading * kDeg;
    prepared.push_back(std::move(section));
    local.clips.push_back(std::move(r));
  }
  std::vector<motions::GaitExample> examples;
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (local.clips[j].parameter == local.clips[i].parameter)
        return failed(takes[i].file + " and " + takes[j].file + " have the same estimated " +
                      gait_parameter_name(family) + " " + std::to_string(local.clips[i].parameter));
    examples.push_back({&prepared[i], local.clips[i].parameter});
  }
  motions::GaitGridOptions grid_options;
  grid_options.grid_name = grid_name;
  grid_options.parameter_name = gait_parameter_name(family);
  grid_options.cycle = cycle_options;
  grid_options.sample_count = options.sample_count;
  grid_options.grid_nodes = options.grid_nodes;
  if (grid_options.grid_nodes == 0) {
    std::vector<float> sorted;
    for (const CaptureClipReport& c : local.clips) sorted.push_back(c.parameter);
    std::sort(sorted.begin(), sorted.end());
    double gap = sorted.back() - sorted.front();
    for (std::size_t i = 1; i < sorted.size(); ++i) gap = std::min<double>(gap, sorted[i] - sorted[i - 1]);
    const double spacing = 0.4 * gap;
    const double nodes = std::ceil((sorted.back() - sorted.front()) / spacing - 1e-6) + 1.0;
    grid_options.grid_nodes = static_cast<std::uint32_t>(std::clamp(nodes, 2.0, 65.0));
  }
  std::string why;
  auto grid = motions::build_gait_grid(ref, examples, grid_options, &local.grid, &why);
  if (!grid) return failed(why);
  for (std::size_t i = 0; i < local.clips.size(); ++i) {
    const motions::CycleReport& c = local.grid.cycles[i];
    CaptureClipReport& r = local.clips[i];
    r.cycle_duration_s = c.duration;
    r.step_length_m = 0.5 * std::hypot(static_cast<double>(c.displacement.x), static_cast<double>(c.displacement.z));
    r.seam_position_before_m = c.seam_position_before;
    r.seam_position_after_m = c.seam_position_after;
  }
  std::vector<motion::MotionGrid> grids;
  grids.push_back(std::move(*grid));
  auto database = motion::Database::Create(ref, std::move(grids), &why);
  if (!database) return failed(why);
  if (report) *report = std::move(local);
  return database;
}

std::optional<motion::Database> build_speed_gait(std::span<const CaptureClip> takes, const CaptureGaitOptions& options,
                                                 CaptureGaitReport* report, std::string* error) {
  return build_capture_gait(GaitFamily::kSpeed, takes, options, report, error);
}
std::optional<motion::Database> build_turn_gait(std::span<const CaptureClip> takes, const CaptureGaitOptions& options,
                                                CaptureGaitReport* report, std::string* error) {
  return build_capture_gait(GaitFamily::kTurn, takes, options, report, error);
}
std::optional<motion::Database> build_slope_gait(std::span<const CaptureClip> takes, const CaptureGaitOptions& options,
                                                 CaptureGaitReport* report, std::string* error) {
  return build_capture_gait(GaitFamily::kSlope, takes, options, report, error);
}

std::optional<motions::Clip> play_gait(const motion::Database& database, float from, float to, double seconds,
                                       double frame_rate_hz, std::string* error) {
  auto failed = [&](std::string why) -> std::optional<motions::Clip> {
    if (error) *error = std::move(why);
    return std::nullopt;
  };
  if (database.grids().empty() || database.grids()[0].kind != motion::MotionKind::kCycle)
    return failed("database has no cycle grid");
  if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz) || !(seconds >= 0.0) || !std::isfinite(seconds))
    return failed("play_gait: frame rate must be > 0 and seconds >= 0, both finite");
  motions::Clip out;
  out.name = "gait";
  out.segment_count = database.skeleton().segment_count();
  out.frame_rate_hz = frame_rate_hz;
  const auto frames = static_cast<std::size_t>(std::floor(seconds * frame_rate_hz + 1e-9)) + 1;
  synthesis::GaitState state;
  synthesis::MotionWindow window;
  for (std::size_t f = 0; f < frames; ++f) {
    const float u = frames > 1 ? static_cast<float>(f) / static_cast<float>(frames - 1) : 0.0f;
    const float parameter = (1.0f - u) * from + u * to;
    if (const auto st = synthesis::MotionWindow::Compute(database, 0, {&parameter, 1}, &window); !st)
      return failed(st.error);
    const synthesis::GaitStepJob step{&window, f == 0 ? 0.0 : 1.0 / frame_rate_hz, &state, out.append_frame()};
    if (const auto st = step.Run(); !st) return failed(st.error);
  }
  return out;
}

double max_frame_displacement(const motions::Clip& clip) {
  double worst = 0.0;
  for (std::size_t f = 1; f < clip.frame_count(); ++f)
    for (std::size_t s = 0; s < clip.segment_count; ++s)
      worst = std::max<double>(worst, glm::length(clip.frame(f).position(s) - clip.frame(f - 1).position(s)));
  return worst;
}

}  // namespace interpose::capture
