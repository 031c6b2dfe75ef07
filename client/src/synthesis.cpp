#include "interpose/client/synthesis.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "interpose/motion/kinematics.h"
#include "interpose/synthesis/motion_synthesis.h"
#include "interpose/wire/quantize.h"

namespace interpose::client {

using motion::JobStatus;
using motion::Quat;
using motion::Vec3;

namespace {

constexpr double kQ16 = 65536.0;
constexpr const char* kCannotPrepare = "synthesis: the update cannot be prepared (see the detail)";

// Reach-pose refinement: the same figures as the reach evaluation's default.
constexpr std::uint32_t kReachIterations = 6;
constexpr float kReachTolerance = 1e-4f;

// Rotation by `degrees` about a coordinate axis (0 = x, 1 = y, 2 = z), by the
// deterministic sine and cosine of the half angle.
Quat about_axis(int axis, double degrees) {
  double s = 0.0, c = 1.0;
  actions::sincos_turns(degrees / 720.0, &s, &c);  // half angle, in turns
  const float sine = static_cast<float>(s);
  return Quat(static_cast<float>(c), axis == 0 ? sine : 0.0f, axis == 1 ? sine : 0.0f, axis == 2 ? sine : 0.0f);
}

void place(const Placement& placement, motion::PoseView pose) {
  if (placement.identity()) return;
  for (std::size_t i = 0; i < pose.segment_count; ++i) {
    pose.set_position(i, placement.rotation * pose.position(i) + placement.offset);
    pose.set_orientation(i, placement.rotation * pose.orientation(i));
  }
}

double heading_of(const Quat& q) {
  // Yaw part of a rotation: the heading of its forward (+z) axis about +y.
  const Vec3 forward = q * Vec3(0.0f, 0.0f, 1.0f);
  return std::atan2(static_cast<double>(forward.x), static_cast<double>(forward.z)) * 180.0 / 3.14159265358979323846;
}


}  // namespace

JobStatus synthesize_grid(const motion::Database& database, std::size_t grid, std::span<const float> params,
                          double elapsed_s, motion::PoseView out) {
  synthesis::MotionWindow window;
  if (JobStatus s = synthesis::MotionWindow::Compute(database, grid, params, &window); !s) return s;
  return synthesis::MotionFrameJob{&window, elapsed_s, out}.Run();
}

motion::Quat heading_rotation(double heading_deg) { return about_axis(1, heading_deg); }

Placement placement_of(const pb::Anchor& anchor) {
  Placement p;
  p.offset = Vec3(wire::metres_from_mm(anchor.x_mm()), wire::metres_from_mm(anchor.y_mm()),
                  wire::metres_from_mm(anchor.z_mm()));
  p.heading_deg = static_cast<double>(anchor.heading_cdeg()) / 100.0;
  p.rotation = anchor.heading_cdeg() == 0 ? Quat(1.0f, 0.0f, 0.0f, 0.0f) : heading_rotation(p.heading_deg);
  p.phase = static_cast<double>(anchor.phase_q16() & 0xffffu) / kQ16;
  return p;
}

std::optional<pb::Anchor> make_anchor(const Vec3& offset_m, double heading_deg, double phase, std::string* error) {
  if (!std::isfinite(heading_deg) || !std::isfinite(phase)) {
    if (error) *error = "anchor heading or phase is not finite";
    return std::nullopt;
  }
  const auto x = wire::quantize(offset_m.x, 1000.0, "anchor x", error);
  const auto y = wire::quantize(offset_m.y, 1000.0, "anchor y", error);
  const auto z = wire::quantize(offset_m.z, 1000.0, "anchor z", error);
  if (!x || !y || !z) return std::nullopt;
  double cdeg = std::round(heading_deg * 100.0);
  cdeg = std::remainder(cdeg, 36000.0);  // [-18000, 18000]
  const double q = std::round((phase - std::floor(phase)) * kQ16);
  pb::Anchor anchor;
  anchor.set_x_mm(*x);
  anchor.set_y_mm(*y);
  anchor.set_z_mm(*z);
  anchor.set_heading_cdeg(static_cast<std::int32_t>(cdeg));
  anchor.set_phase_q16(static_cast<std::uint32_t>(q) & 0xffffu);
  return anchor;
}

Synthesizer::Synthesizer(const motion::Database& database)
    : database_(database), scratch_(database.skeleton().segment_count()) {
  if (const motion::MotionGrid* grid = database.find_grid(wire::kReachGridName))
    reach_ = reach::ReachSpace::Create(database.skeleton(), *grid, &missing_reach_);
  else
    missing_reach_ = std::string("the database has no '") + wire::kReachGridName + "' grid";
  reach_motion_ = actions::ReachMotionSpace::Create(database, wire::kReachMotionGridName, &missing_reach_motion_);
  if (auto walk = database.find_grid_index(wire::kWalkGridName);
      walk && database.grids()[*walk].kind == motion::MotionKind::kCycle && database.grids()[*walk].grid.dimensions() == 1)
    walk_grid_ = *walk;
  else
    missing_walk_ = "the database has no 1-D cycle grid 'walk'";
}

bool Synthesizer::prepare(const pb::ParameterUpdate& update, PreparedMotion* out, std::string* error) const {
  std::string why;
  if (out == nullptr) {
    why = "prepare: output is null";
  } else {
    *out = PreparedMotion{};
    out->start_ms = static_cast<double>(update.start_ms());
    out->placement = placement_of(update.anchor());
    why = prepare_local(update, out);
    if (why.empty()) {
      out->kind = update.kind_case();
      return true;
    }
    *out = PreparedMotion{};  // invalid, as documented
  }
  if (error) *error = why;
  return false;
}

std::string Synthesizer::missing_path_spaces() const {
  if (!reach_) return missing_reach_;
  if (!reach_motion_) return missing_reach_motion_;
  return {};
}

std::string Synthesizer::prepare_local(const pb::ParameterUpdate& update, PreparedMotion* m) const {
  using std::string;
  const string ok;
  const std::size_t segments = segment_count();
  auto constant_pose = [&]() -> motion::PoseView {
    m->constant = true;
    m->pose = motion::Pose(segments);
    return m->pose.view();
  };
  auto cycle_from_window = [&]() {
    m->cycle = true;
    m->gait = synthesis::GaitState{};
    m->gait.phase = m->placement.phase;
    m->gait.root_offset = m->placement.offset;
    m->gait.root_rotation = m->placement.rotation;
  };
  switch (update.kind_case()) {
    case pb::ParameterUpdate::kReachPose: {
      if (!reach_) return string("reach_pose: " + missing_reach_);
      const Vec3 target = wire::reach_target(update.reach_pose());
      const motion::PoseView pose = constant_pose();
      if (JobStatus s = reach::ReachJob{&*reach_, target, true, kReachIterations, kReachTolerance, pose, nullptr}.Run(); !s)
        return string(std::string("reach_pose: ") + s.error);
      place(m->placement, pose);
      return ok;
    }
    case pb::ParameterUpdate::kReachMotion: {
      if (!reach_motion_) return string("reach_motion: " + missing_reach_motion_);
      const pb::ReachMotion& r = update.reach_motion();
      const Vec3 target(wire::metres_from_mm(r.x_mm()), wire::metres_from_mm(r.y_mm()), wire::metres_from_mm(r.z_mm()));
      if (JobStatus s = actions::ReachMotionPlanJob{&*reach_motion_, target, {}, scratch_.view(), &m->reach_motion}.Run(); !s)
        return string(std::string("reach_motion: ") + s.error);
      return ok;
    }
    case pb::ParameterUpdate::kWalk: {
      if (!walk_grid_) return string("walk: " + missing_walk_);
      const float slope = wire::degrees_from_cdeg(update.walk().slope_cdeg());
      if (JobStatus s = synthesis::MotionWindow::Compute(database_, *walk_grid_, {&slope, 1}, &m->window); !s)
        return string(std::string("walk: ") + s.error);
      cycle_from_window();
      return ok;
    }
    case pb::ParameterUpdate::kWrite: {
      if (string why = missing_path_spaces(); !why.empty()) return "write: " + why;
      const pb::Write& w = update.write();
      const pb::BoardPose& b = w.board();
      // Heading 0: the board faces the figure (normal -z), text running along -x (the figure's left to right).
      const Quat orientation = heading_rotation(180.0 + static_cast<double>(b.heading_cdeg()) / 100.0) *
                               about_axis(0, static_cast<double>(b.tilt_cdeg()) / 100.0);
      const writing::Board board = writing::Board::FromPose(
          Vec3(wire::metres_from_mm(b.x_mm()), wire::metres_from_mm(b.y_mm()), wire::metres_from_mm(b.z_mm())),
          orientation);
      writing::LayoutOptions layout;
      layout.letter_height = static_cast<float>(w.letter_height_mm()) / 1000.0f;
      std::string error;
      auto path = writing::layout_text(w.text(), board, layout, &error);
      if (!path) return string("write: " + error);
      m->hand_path = std::make_shared<const writing::HandPath>(std::move(*path));
      if (JobStatus s = actions::WritingPlanJob{&*reach_motion_, m->hand_path.get(), {}, scratch_.view(), &m->path}.Run(); !s)
        return string(std::string("write: ") + s.error);
      return ok;
    }
    case pb::ParameterUpdate::kHelix: {
      if (string why = missing_path_spaces(); !why.empty()) return "helix: " + why;
      const pb::Helix& h = update.helix();
      actions::Helix helix;
      helix.centre = Vec3(wire::metres_from_mm(h.centre_x_mm()), wire::metres_from_mm(h.centre_y_mm()),
                          wire::metres_from_mm(h.centre_z_mm()));
      double s = 0.0, c = 1.0;
      actions::sincos_turns(static_cast<double>(h.axis_heading_cdeg()) / 36000.0, &s, &c);
      const float direction = h.rise_mm_per_turn() < 0 ? -1.0f : 1.0f;  // the pitch is >= 0: a negative rise reverses the axis
      helix.axis = direction * Vec3(static_cast<float>(s), 0.0f, static_cast<float>(c));
      helix.radius = static_cast<float>(h.radius_mm()) / 1000.0f;
      helix.pitch = std::fabs(wire::metres_from_mm(h.rise_mm_per_turn()));
      helix.turns = static_cast<float>(h.turns_cturn()) / 100.0f;
      if (const char* why = helix.validate()) return string(why);
      m->helix = helix;
      if (JobStatus st = actions::HelixPlanJob{&*reach_motion_, helix, {}, scratch_.view(), &m->path}.Run(); !st)
        return string(std::string("helix: ") + st.error);
      return ok;
    }
    case pb::ParameterUpdate::kIdle: {
      // The rest pose: where every reach motion starts.
      std::size_t grid = 0;
      if (reach_motion_) grid = reach_motion_->grid_index;
      else if (database_.grids().empty()) return string("idle: the database has no grid");
      const motion::PoseConstView rest = database_.node_pose(grid, 0, 0);
      const motion::PoseView pose = constant_pose();
      std::copy_n(rest.data, pose.floats().size(), pose.data);
      place(m->placement, pose);
      return ok;
    }
    case pb::ParameterUpdate::kGeneric: {
      const pb::Generic& generic = update.generic();
      if (generic.grid() >= database_.grids().size())
        return string("generic: grid " + std::to_string(generic.grid()) + " does not exist");
      std::array<float, motion::kMaxGridDimensions> values{};
      const std::size_t n = static_cast<std::size_t>(generic.values_size());
      if (n != database_.grids()[generic.grid()].grid.dimensions() || n > values.size())
        return string("generic: value count differs from the grid's dimensions");
      wire::generic_values(generic, {values.data(), n});
      if (JobStatus s = synthesis::MotionWindow::Compute(database_, generic.grid(), {values.data(), n}, &m->window); !s)
        return string(std::string("generic: ") + s.error);
      if (m->window.grid->kind == motion::MotionKind::kCycle) {
        cycle_from_window();
      } else if (m->window.grid->kind == motion::MotionKind::kStaticPose) {
        const motion::PoseView pose = constant_pose();
        if (JobStatus s = synthesis::MotionFrameJob{&m->window, 0.0, pose}.Run(); !s) return string("generic: ") + s.error;
        place(m->placement, pose);
      }
      return ok;
    }
    case pb::ParameterUpdate::KIND_NOT_SET: break;
  }
  return string("synthesis: update carries no parameter kind");
}

JobStatus Synthesizer::evaluate(const PreparedMotion& m, double time_ms, motion::PoseView out) const {
  if (!m.valid()) return JobStatus::Fail("evaluate: the motion is not prepared");
  if (!std::isfinite(time_ms)) return JobStatus::Fail("evaluate: time is not finite");
  if (out.data == nullptr || out.segment_count != segment_count())
    return JobStatus::Fail("evaluate: output pose does not match the skeleton");
  return evaluate_at(m, (time_ms - m.start_ms) / 1000.0, out, nullptr);
}

JobStatus Synthesizer::evaluate_at(const PreparedMotion& m, double elapsed_s, motion::PoseView out,
                                   synthesis::GaitState* state_out) const {
  if (m.constant) {
    std::copy_n(m.pose.view().data, out.floats().size(), out.data);
    return JobStatus::Ok();
  }
  if (m.cycle) {
    synthesis::GaitState state = m.gait;
    const JobStatus s = synthesis::GaitStepJob{&m.window, std::max(0.0, elapsed_s), &state, out}.Run();
    if (s && state_out) *state_out = state;
    return s;  // the gait state carries the placement
  }
  JobStatus s = JobStatus::Ok();
  switch (m.kind) {
    case pb::ParameterUpdate::kReachMotion:
      s = actions::ReachMotionFrameJob{&m.reach_motion, elapsed_s, out}.Run();
      break;
    case pb::ParameterUpdate::kHelix:
      s = actions::HelixFrameJob{&m.path, &*reach_, m.helix, elapsed_s, out, scratch_.view(), nullptr}.Run();
      break;
    case pb::ParameterUpdate::kWrite:
      s = actions::WritingFrameJob{&m.path, &*reach_, m.hand_path.get(), elapsed_s, out, scratch_.view(), nullptr}.Run();
      break;
    default:  // finite generic grids
      s = synthesis::MotionFrameJob{&m.window, elapsed_s, out}.Run();
      break;
  }
  if (s) place(m.placement, out);
  return s;
}

JobStatus Synthesizer::synthesize(const pb::ParameterUpdate& update, double time_ms, motion::PoseView out,
                                  std::string* detail) const {
  PreparedMotion prepared;
  if (!prepare(update, &prepared, detail)) return JobStatus::Fail(kCannotPrepare);
  return evaluate(prepared, time_ms, out);
}

bool Synthesizer::continuation_anchor(const PreparedMotion& current, double time_ms, const pb::ParameterUpdate& next,
                                      std::optional<double> heading_deg, pb::Anchor* out, std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = "continuation: " + why;
    return false;
  };
  if (out == nullptr) return fail("output is null");
  if (!current.valid()) return fail("the current motion is not prepared");
  if (!std::isfinite(time_ms)) return fail("time is not finite");
  motion::Pose now(segment_count());
  synthesis::GaitState state;
  if (JobStatus s = evaluate_at(current, (time_ms - current.start_ms) / 1000.0, now.view(), &state); !s)
    return fail(s.error);
  const double heading =
      heading_deg ? *heading_deg : (current.cycle ? heading_of(state.root_rotation) : current.placement.heading_deg);
  const bool next_is_cycle =
      next.kind_case() == pb::ParameterUpdate::kWalk ||
      (next.kind_case() == pb::ParameterUpdate::kGeneric && next.generic().grid() < database_.grids().size() &&
       database_.grids()[next.generic().grid()].kind == motion::MotionKind::kCycle);
  const double phase = current.cycle && next_is_cycle ? state.phase : 0.0;
  std::string why;
  if (!current.cycle && !next_is_cycle) {
    // Standing to standing: the feet stay where they are (matching the
    // roots would slide them by the difference of the two poses' roots).
    auto anchor = make_anchor(current.placement.offset, heading, 0.0, &why);
    if (!anchor) return fail(why);
    *out = *anchor;
    return true;
  }
  // The next motion at its start, rotated but not yet translated: the offset
  // is whatever puts its root where the current root is.
  auto trial = make_anchor(Vec3(0.0f), heading, phase, &why);
  if (!trial) return fail(why);
  pb::ParameterUpdate probe = next;
  *probe.mutable_anchor() = *trial;
  probe.set_start_ms(0);
  PreparedMotion start;
  if (!prepare(probe, &start, &why)) return fail(why);
  motion::Pose first(segment_count());
  if (JobStatus s = evaluate_at(start, 0.0, first.view(), nullptr); !s) return fail(s.error);
  auto anchor = make_anchor(now.position(0) - first.position(0), heading, phase, &why);
  if (!anchor) return fail(why);
  *out = *anchor;
  return true;
}

}  // namespace interpose::client
