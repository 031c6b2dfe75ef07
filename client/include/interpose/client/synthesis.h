#pragma once
// Client-side synthesis: a pure function of (database, parameters, server
// time) -> pose. Only IEEE operations in a fixed order are used (the motion
// core's pyramid, with FP contraction off), so every client computes
// bit-identical poses for the same avatar and time.
//
// Dispatch is by parameter kind. Built in:
//  - Generic: any grid of the database. Static grids: pyramid over the 2^p
//    corner poses. Motion grids (finite / cycle): the node durations are
//    interpolated multilinearly, the phase (elapsed / duration) picks two
//    samples (sample_lookup.h), and one pyramid of p + 1 dimensions (time
//    first) blends the 2^(p+1) corner samples; p <= 5. (Cycle root
//    displacement is not accumulated here; the gait runtime will.)
//  - ReachPose: the database's "reach" grid at the target position.
// Other kinds (reach motion, walk, write, helix, idle) get handlers from the
// runtimes that implement them (set_handler); until then synthesize() returns
// an error naming the kind.
//
// synthesize() never allocates; handlers must not either.

#include <array>
#include <cstddef>
#include <functional>
#include <span>

#include "interpose/motion/database.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/status.h"
#include "interpose/wire/protocol.h"

namespace interpose::client {

// Pose of grid `grid` at `params` (grid units), `elapsed_s` seconds after the
// motion's start (ignored for static grids). Fails on a bad grid index,
// parameter count or non-finite input; output is then unspecified.
motion::JobStatus synthesize_grid(const motion::Database& database, std::size_t grid, std::span<const float> params,
                                  double elapsed_s, motion::PoseView out);

class Synthesizer {
 public:
  // A handler computes the pose for one kind. time_ms is server time.
  using Handler = std::function<motion::JobStatus(const motion::Database&, const pb::ParameterUpdate&,
                                                  double time_ms, motion::PoseView out)>;

  explicit Synthesizer(const motion::Database& database);

  // Replaces the handler of one kind (e.g. the reach runtime for kReachMotion).
  void set_handler(pb::ParameterUpdate::KindCase kind, Handler handler);
  bool has_handler(pb::ParameterUpdate::KindCase kind) const;

  // out.segment_count must equal the skeleton's.
  motion::JobStatus synthesize(const pb::ParameterUpdate& update, double time_ms, motion::PoseView out) const;

  const motion::Database& database() const { return database_; }

 private:
  static constexpr std::size_t kKinds = 16;
  const motion::Database& database_;
  std::array<Handler, kKinds> handlers_;
};

}  // namespace interpose::client
