#pragma once
// Client-side synthesis: a pure function of (database, parameter update,
// server time) -> pose. Every kind of the protocol has its runtime here:
//  - reach_pose   the static reach grid ("reach"), reach::ReachJob with limb
//                 lengths enforced and iterative accuracy (computed once);
//  - reach_motion rest -> reach -> return, actions::ReachMotionPlanJob once,
//                 actions::ReachMotionFrameJob per frame ("reach_motion");
//  - walk         the "walk" cycle grid at the slope, synthesis::GaitStepJob
//                 from the update's anchor (phase, position, heading);
//  - write        the text laid out on the board (writing::layout_text),
//                 actions::WritingPlanJob once, WritingFrameJob per frame;
//  - helix        actions::HelixPlanJob once, HelixFrameJob per frame;
//  - idle         the rest pose (first pose of the reach motions);
//  - generic      any grid: static and finite grids through
//                 synthesis::MotionFrameJob at the elapsed time (finite
//                 motions clamp), cycle grids through GaitStepJob like walk.
// Every pose is finally placed by the update's Anchor: rotated by its heading
// about +y, then translated by its offset (protocol.proto). Anchors are
// sticky on the wire; the Synthesizer takes an update whose anchor is already
// resolved (wire::carry_anchor: the Client's replicas and the server's
// snapshot do it), and an absent anchor here means the origin.
//
// Two steps, so that playback never allocates:
//  - prepare(update) -> PreparedMotion: everything that costs more than a
//    frame (plans with their refinement iterations, the laid-out text, the
//    static pose). Once per update; may allocate (the writing path).
//  - evaluate(prepared, time_ms) -> pose: per frame; never allocates.
// synthesize() does both, for one-off use.
//
// Determinism: only IEEE operations in a fixed order (the motion core's
// kernels, FP contraction off project-wide, sines and cosines by
// actions::sincos_turns, never libm), so every client computes bit-identical
// poses for the same database, update and time.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "interpose/actions/path_motion.h"
#include "interpose/actions/reach_motion.h"
#include "interpose/motion/database.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/status.h"
#include "interpose/reach/reach_query.h"
#include "interpose/synthesis/gait_playback.h"
#include "interpose/synthesis/motion_window.h"
#include "interpose/wire/protocol.h"
#include "interpose/writing/layout.h"

namespace interpose::client {

// Pose of grid `grid` at `params` (grid units), `elapsed_s` seconds after the
// motion's start (ignored for static grids; finite motions clamp, cycles wrap
// without root progression). synthesis::MotionWindow + MotionFrameJob. Fails
// on a bad grid index, parameter count or non-finite input.
motion::JobStatus synthesize_grid(const motion::Database& database, std::size_t grid, std::span<const float> params,
                                  double elapsed_s, motion::PoseView out);

// The placement of an update (protocol Anchor), dequantized.
struct Placement {
  motion::Vec3 offset{0.0f};                           // metres
  motion::Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};      // about +y by heading
  double heading_deg = 0.0;
  double phase = 0.0;                                  // [0, 1)
  bool identity() const { return offset == motion::Vec3(0.0f) && rotation == motion::Quat(1.0f, 0.0f, 0.0f, 0.0f); }
};
Placement placement_of(const pb::Anchor& anchor);
// Rotation by heading_deg about +y (deterministic: actions::sincos_turns).
motion::Quat heading_rotation(double heading_deg);
// An Anchor for a placement (quantized: mm, 1/100 degree, 1/65536 cycle;
// heading wrapped into [-180, 180], phase into [0, 1)). Fails on non-finite
// input or a coordinate beyond the wire's range.
std::optional<pb::Anchor> make_anchor(const motion::Vec3& offset_m, double heading_deg, double phase,
                                      std::string* error);

// An update made ready for playback. Plain data plus the shared, immutable
// writing path; copyable. Valid only with the Synthesizer (and so the
// Database) that prepared it.
struct PreparedMotion {
  pb::ParameterUpdate::KindCase kind = pb::ParameterUpdate::KIND_NOT_SET;
  double start_ms = 0.0;
  Placement placement;
  bool constant = false;    // the pose does not depend on time (reach_pose, idle, static grids)
  motion::Pose pose;        // constant kinds: the pose, placed
  bool cycle = false;       // walk, generic cycle grids: gait playback from `gait`
  synthesis::MotionWindow window;   // generic, walk
  synthesis::GaitState gait;        // cycle state at start_ms
  actions::ReachMotionPlan reach_motion;
  actions::PathMotionPlan path;     // helix, write
  actions::Helix helix;
  std::shared_ptr<const writing::HandPath> hand_path;  // write

  bool valid() const { return kind != pb::ParameterUpdate::KIND_NOT_SET; }
};

class Synthesizer {
 public:
  // Resolves the database's reach, reach-motion and walk grids once. Kinds
  // whose grid the database lacks fail in prepare() with a message naming it.
  explicit Synthesizer(const motion::Database& database);

  // Fails (false, *error says what) on: an update without a kind, a grid the
  // database lacks, a parameter the runtime rejects (text outside the
  // alphabet, a degenerate helix, ...); *out is then invalid.
  bool prepare(const pb::ParameterUpdate& update, PreparedMotion* out, std::string* error = nullptr) const;
  // The pose at server time time_ms (before the start: the motion's first
  // pose). out.segment_count must equal the skeleton's. Never allocates.
  motion::JobStatus evaluate(const PreparedMotion& motion, double time_ms, motion::PoseView out) const;
  // prepare + evaluate (allocates). *detail gets prepare's message.
  motion::JobStatus synthesize(const pb::ParameterUpdate& update, double time_ms, motion::PoseView out,
                               std::string* detail = nullptr) const;

  // The anchor under which `next` continues `current` at server time
  // time_ms. When either is a cycle (walking), the root segment does not
  // jump: its position is kept (to the wire's millimetre) and, when both are
  // cycles, the phase too. Between two standing motions the placement is
  // kept, so the feet do not slide. The heading is heading_deg when given,
  // else the current one. next's own anchor is ignored. Fails when either
  // motion cannot be synthesized.
  bool continuation_anchor(const PreparedMotion& current, double time_ms, const pb::ParameterUpdate& next,
                           std::optional<double> heading_deg, pb::Anchor* out, std::string* error = nullptr) const;

  const motion::Database& database() const { return database_; }
  std::size_t segment_count() const { return database_.skeleton().segment_count(); }

 private:
  std::string prepare_local(const pb::ParameterUpdate& update, PreparedMotion* out) const;  // "" or why not
  std::string missing_path_spaces() const;  // "" when the helix and writing runtimes have their grids
  // Pose at elapsed_s after the start; for cycles *state_out (optional)
  // receives the gait state there.
  motion::JobStatus evaluate_at(const PreparedMotion& motion, double elapsed_s, motion::PoseView out,
                                synthesis::GaitState* state_out) const;

  const motion::Database& database_;
  std::optional<reach::ReachSpace> reach_;
  std::optional<actions::ReachMotionSpace> reach_motion_;
  std::optional<std::size_t> walk_grid_;
  std::string missing_reach_, missing_reach_motion_, missing_walk_;
  // Scratch pose for the path jobs: evaluate is logically const and runs on
  // the owner's thread only (Client is single-threaded).
  mutable motion::Pose scratch_;
};

}  // namespace interpose::client
