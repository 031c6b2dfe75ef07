#pragma once
// Seeded random motion databases for synthesis tests and benchmarks: a chain
// skeleton of any segment count and a regular grid of any dimension whose node
// motions rotate every segment at a constant random angular velocity (so
// neighbouring samples are a controlled angle apart) from a random start.

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/motion/skeleton.h"

namespace interpose::testing {

struct RandomGridSpec {
  std::size_t segments = 31;
  std::size_t dimensions = 3;
  std::uint32_t nodes_per_axis = 2;
  std::uint32_t sample_count = 60;
  motion::MotionKind kind = motion::MotionKind::kFinite;
  float max_step_rad = 0.1f;  // largest rotation angle between neighbouring samples
  bool key_times = true;
  bool displacements = false;
  std::uint32_t seed = 7;
};

// Uniform float in [lo, hi) from the raw 32-bit generator output (the
// standard distributions are implementation-defined; this is not).
inline float seeded_uniform(std::mt19937& rng, float lo, float hi) {
  return lo + (hi - lo) * static_cast<float>(rng() >> 8) * (1.0f / 16777216.0f);
}

inline motion::Database random_motion_database(const RandomGridSpec& spec) {
  using namespace motion;
  std::vector<SegmentDef> segments;
  for (std::size_t i = 0; i < spec.segments; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "s%zu", i);
    segments.push_back({name, static_cast<int>(i) - 1, LinkKind::kRigid,
                        i == 0 ? Vec3(0.0f) : Vec3(0.0f, 0.1f, 0.0f), 0.0f, Vec3(0.0f, -1.0f, 0.0f)});
  }
  std::string error;
  auto skeleton = Skeleton::Create(std::move(segments), {}, &error);
  std::vector<GridAxis> axes(spec.dimensions, GridAxis{0.0f, 1.0f, spec.nodes_per_axis});
  auto grid = RegularGrid::Create(axes, &error);
  MotionGrid m{"random", std::vector<std::string>(spec.dimensions, "p"), "", *grid, motion::MotionKind::kFinite,
               1, {}, {}, {}, {}};
  m.kind = spec.kind;
  m.sample_count = spec.sample_count;
  std::mt19937 rng(spec.seed);
  const std::size_t floats = pose_float_count(spec.segments);
  const std::uint32_t nodes = m.grid.node_count();
  m.poses.assign(static_cast<std::size_t>(nodes) * spec.sample_count * floats, 0.0f);
  for (std::uint32_t n = 0; n < nodes; ++n) {
    m.durations.push_back(seeded_uniform(rng, 0.8f, 2.5f));
    if (spec.key_times) m.key_times.push_back(seeded_uniform(rng, 0.3f, 0.7f));
    if (spec.displacements)
      m.cycle_displacements.push_back(Vec3(seeded_uniform(rng, -0.1f, 0.1f), seeded_uniform(rng, -0.2f, 0.2f),
                                           seeded_uniform(rng, 0.8f, 1.6f)));
  }
  auto random_axis = [&rng] {
    return glm::normalize(Vec3(seeded_uniform(rng, -1, 1), seeded_uniform(rng, -1, 1), seeded_uniform(rng, -1, 1)) +
                          Vec3(1e-3f, 0.0f, 0.0f));
  };
  for (std::size_t seg = 0; seg < spec.segments; ++seg) {
    // One base motion per segment; each node differs from it by a fixed
    // rotation of up to 0.5 rad, so corners stay well under 180 degrees
    // apart (where the shortest arc is ambiguous), as in real example sets.
    const Quat start = glm::angleAxis(seeded_uniform(rng, 0.0f, 3.1f), random_axis());
    const Vec3 axis = random_axis();
    const float step = seeded_uniform(rng, 0.2f, 1.0f) * spec.max_step_rad;
    const Vec3 velocity(seeded_uniform(rng, -0.02f, 0.02f), seeded_uniform(rng, -0.02f, 0.02f),
                        seeded_uniform(rng, -0.02f, 0.02f));
    for (std::uint32_t n = 0; n < nodes; ++n) {
      const Quat offset = glm::angleAxis(seeded_uniform(rng, 0.0f, 0.5f), random_axis());
      const Vec3 p0(seeded_uniform(rng, -1, 1), seeded_uniform(rng, -1, 1), seeded_uniform(rng, -1, 1));
      const Vec3 disp = spec.displacements ? m.cycle_displacements[n] : Vec3(0.0f);
      for (std::uint32_t s = 0; s < spec.sample_count; ++s) {
        const PoseView pose{m.poses.data() + (static_cast<std::size_t>(n) * spec.sample_count + s) * floats,
                            spec.segments};
        if (seg == 0) pose.reset();
        pose.set_orientation(seg, normalize_or_identity(offset * start * glm::angleAxis(step * static_cast<float>(s), axis)));
        // Cycles progress linearly by their displacement (sample n == sample 0 + displacement).
        const Vec3 progress = spec.kind == MotionKind::kCycle
                                  ? disp * (static_cast<float>(s) / static_cast<float>(spec.sample_count))
                                  : velocity * static_cast<float>(s);
        pose.set_position(seg, p0 + progress);
      }
    }
  }
  std::vector<MotionGrid> grids;
  grids.push_back(std::move(m));
  auto db = Database::Create(std::move(*skeleton), std::move(grids), &error);
  if (!db) throw std::runtime_error(error);
  return std::move(*db);
}

}  // namespace interpose::testing
