#pragma once
// The runtime motion database: immutable, built once by the offline builders
// (pre-processing), read by synthesis, and distributed by the server.
//
// A database is one skeleton plus named MotionGrids. A MotionGrid is a regular
// grid (grid.h) over its parameters; each node holds one motion: sample_count
// uniformly spaced poses (1 for a static pose) and a duration. All node poses
// live in one contiguous float array, node-major then sample-major, each pose
// pose_float_count(segments) floats in the layout of pose.h:
//   poses[(node * sample_count + sample) * pose_float_count(segments) + ...]
// so a synthesis window reads 2^p contiguous runs.
//
// Invariants checked by Database::Create (violations return an error naming the
// grid, node, sample and segment): every orientation unit, every position
// finite, padding lanes neutral, array sizes consistent, durations finite and
// >= 0 (> 0 for motions with more than one sample), unique non-empty grid names,
// cycle rotations (when present) one unit quaternion per node.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "interpose/motion/grid.h"
#include "interpose/motion/pose.h"
#include "interpose/motion/sample_lookup.h"
#include "interpose/motion/skeleton.h"

namespace interpose::motion {

enum class MotionKind : std::uint8_t {
  kStaticPose = 0,  // sample_count == 1, duration 0
  kFinite = 1,      // played once; SamplePolicy::kClamp
  kCycle = 2,       // loops seamlessly; SamplePolicy::kWrap
};

struct MotionGrid {
  std::string name;                          // e.g. "reach", "walk_slope"
  std::vector<std::string> parameter_names;  // one per grid dimension, e.g. "hand_x_m"
  std::string parameter_site;                // optional: the skeleton site the parameters measure (reach)
  RegularGrid grid;
  MotionKind kind = MotionKind::kStaticPose;
  std::uint32_t sample_count = 1;            // samples per node motion
  std::vector<float> durations;              // seconds per node (0 for static poses)
  std::vector<float> key_times;              // optional, normalized time of each node's key instant
  std::vector<Vec3> cycle_displacements;     // optional (cycles): root advance per cycle per node, metres
  std::vector<float> poses;                  // node-major, sample-major, pose layout
  // Optional (cycles): per node, the rotation (unit quaternion) of the root
  // frame from the start of one cycle to the start of the next, in the
  // frame of the cycle start; for gait a yaw about +y (a turning walk).
  // Empty means identity for every node. With rotations, a cycle's sample n
  // (the next cycle's start) is cycle_rotations[node] * sample 0 +
  // cycle_displacements[node] (positions rotated, orientations
  // premultiplied), and poses are stored relative to the cycle start
  // position and heading.
  std::vector<Quat> cycle_rotations{};

  SamplePolicy sample_policy() const { return kind == MotionKind::kCycle ? SamplePolicy::kWrap : SamplePolicy::kClamp; }
};

class Database {
 public:
  static std::optional<Database> Create(Skeleton skeleton, std::vector<MotionGrid> grids, std::string* error);

  const Skeleton& skeleton() const { return skeleton_; }
  std::span<const MotionGrid> grids() const { return grids_; }
  const MotionGrid* find_grid(std::string_view name) const;
  std::optional<std::size_t> find_grid_index(std::string_view name) const;

  std::size_t floats_per_pose() const { return pose_float_count(skeleton_.segment_count()); }
  // The pose of one sample of one node.
  PoseConstView node_pose(std::size_t grid, std::uint32_t node, std::uint32_t sample) const;
  // Bytes of pose, duration and metadata payload (what storage/transmission costs).
  std::size_t payload_bytes() const;

 private:
  Database(Skeleton skeleton, std::vector<MotionGrid> grids)
      : skeleton_(std::move(skeleton)), grids_(std::move(grids)) {}
  Skeleton skeleton_;
  std::vector<MotionGrid> grids_;
};

}  // namespace interpose::motion
