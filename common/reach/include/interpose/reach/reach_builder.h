#pragma once
// Offline pre-processing for reach by interpolation (paper section 3): raw
// examples (reach_examples.h) -> a regular grid over the site position whose
// node poses are immutable runtime data (a motion::MotionGrid for a
// motion::Database). Library interpose::reach_builder; it depends on the
// run-time library interpose::reach (to measure the grid it builds), never the
// other way round.
//
// Structured path (build_reach_grid, examples with planes[k][j] filled):
// resampling one dimension at a time, as the paper does.
//  1. Along each line: the pose with site x == X is interpolated between the
//     two consecutive examples whose site x brackets X (lerp positions, slerp
//     orientations: motion/math.h), coefficient first guessed by eq. 3 and then
//     corrected by the secant method until the interpolated pose's site x is X.
//  2. Across the lines of a plane: the line results at the same X, ordered by
//     height, are interpolated the same way in y (secant on the coefficient).
//  3. Across planes: the plane results at the same (X, Y) are interpolated in z.
//  4. Node refinement: the three stages fix one coordinate each, so the other
//     two drift a little (lines are not straight). For each node g the builder
//     runs Newton steps q <- q - J^-1 (site(V(q)) - g), where V is stages 1-3
//     evaluated at q and J starts as the identity (Broyden updates, step
//     halving, one finite-difference Jacobian when a step fails to improve),
//     until |site - g| <= tolerance_m or max_refine_iterations, V including
//     the limb-length conversion when exact_limb_lengths is set. The residual
//     of every node is reported. (Iteration lives here so run time is direct.)
// The grid box is, per dimension, the largest range every line (x), every
// column of lines (y) and every set of planes (z) brackets, filled with nodes
// at the requested spacing and centred; or explicit axes.
//
// Unstructured path (build_reach_grid_from_cloud, `planes` ignored; without
// explicit axes the box is the sites' bounding box shrunk by one spacing on
// each side, and every node of it must be bounded; the
// reach grid is p = 3; the method works for any p <= 3 with a simplex of p + 1
// examples): for each node g, an iterative search for bounding examples: among
// the K site-nearest examples (K = 8, then 16, then 32, then all, until found)
// look for the tetrahedron of 4 examples that contains g (barycentric weights
// all >= 0) with the smallest summed distance to g divided by its shape
// quality (1 regular, -> 0 for slivers: flat tetrahedra from one captured
// plane would make the blend ill-conditioned). Its poses are blended by a
// chain of pairwise interpolations, a-b, then with c, then with d, with
// coefficients from the barycentric weights, heaviest vertices first (so
// positions are exactly the barycentric combination, orientations are
// slerped, and the chain's partial sums stay away from 0). The same node
// refinement as step 4 follows, with barycentric weights of the corrected
// point in the same tetrahedron (extrapolating down to weight -1; switching
// tetrahedra would make the refined map jump). A few nodes can stop above
// tolerance; their residuals are in the report.
//
// Bad input is rejected (nullopt, *error names the example, line, plane or
// node): no skeleton, site not on the skeleton, an example with a different
// skeleton or segment count, non-finite positions, non-unit orientations, a
// line with fewer than 2 examples or whose site x does not advance strictly
// in one direction (zero-length or reversed step), lines/planes not ordered
// by height/depth at a grid column, a grid node no examples bound, or a grid
// with fewer than 2 nodes per dimension.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/motion/grid.h"
#include "interpose/reach/reach_examples.h"

namespace interpose::reach {

struct ReachGridOptions {
  std::string name = "reach";
  std::array<float, 3> spacing{0.04f, 0.05f, 0.04f};  // metres per dimension (x, y, z), > 0
  // Explicit axes instead of the automatic box. Every node must be bounded.
  std::optional<std::array<motion::GridAxis, 3>> axes;
  // Limb-length conversion (motion::LimbLengthJob) of every node pose before
  // its site is measured and refined: stored nodes obey the skeleton exactly,
  // so run-time interpolation is close to it and enforcement moves the hand
  // less. Off: nodes keep the raw interpolated line lengths.
  bool exact_limb_lengths = true;
  std::uint32_t max_refine_iterations = 8;  // node refinement bound (0: stages 1-3 only)
  float tolerance_m = 1e-6f;                // node refinement stop, metres
};

// Accuracy of the finished grid, measured with the run-time query.
struct ReachAccuracy {
  // Direct-query site error at the centre of every cell (the point farthest
  // from the nodes), metres.
  float cell_centre_median_m = 0.0f;
  float cell_centre_p95_m = 0.0f;
  float cell_centre_max_m = 0.0f;
};

struct ReachBuildReport {
  std::vector<float> node_residual_m;          // |site(node pose) - node coordinate| per node
  std::vector<std::uint32_t> node_iterations;  // refinement iterations per node
  float max_residual_m = 0.0f;
  float mean_residual_m = 0.0f;
  std::size_t grid_bytes = 0;  // node pose floats * 4
  ReachAccuracy accuracy;
};

struct ReachBuild {
  motion::MotionGrid grid;  // kind kStaticPose, parameter_site = examples.site, names "hand_x_m"...
  ReachBuildReport report;
};

std::optional<ReachBuild> build_reach_grid(const ReachExamples& examples, const ReachGridOptions& options,
                                           std::string* error);
std::optional<ReachBuild> build_reach_grid_from_cloud(const ReachExamples& examples,
                                                      const ReachGridOptions& options, std::string* error);

// The examples themselves as runtime data for the nearest-example mode
// (reach_query.h ExampleIndex): a 1-D kStaticPose grid over the example index.
// Fails like the builders on bad examples.
std::optional<motion::MotionGrid> build_example_grid(const ReachExamples& examples, std::string name,
                                                     std::string* error);

// The default reach grid: the synthetic actor's session with default
// ActorOptions, structured path, default ReachGridOptions ("reach").
// Deterministic; throws std::logic_error only if the built-in data were broken
// (covered by tests).
ReachBuild build_default_reach_grid();

// The default session's examples as runtime data ("reach_examples") for the
// nearest-example mode; same determinism and failure rule.
motion::MotionGrid build_default_example_grid();

}  // namespace interpose::reach
