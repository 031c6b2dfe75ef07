#pragma once
// Raw reach examples: the input of the offline reach builder
// (interpose::reach_builder). Not runtime data: run-time code never includes it.

#include <cstdint>
#include <string>
#include <vector>

#include "interpose/motion/pose.h"
#include "interpose/motion/skeleton.h"

namespace interpose::reach {

// One captured full-body pose. `skeleton` is the skeleton the pose was
// captured with (nullptr: the set's skeleton); the builder rejects an example
// whose skeleton differs from the set's.
struct Example {
  motion::Pose pose;
  const motion::Skeleton* skeleton = nullptr;
};

struct ReachExamples {
  const motion::Skeleton* skeleton = nullptr;  // not owned; must outlive the set
  std::string site = "right_hand";             // the site whose world position parameterizes the grid
  std::vector<Example> examples;
  // Optional capture structure: planes[k][j] lists, in capture order, the
  // example indices of line j of plane k. Lines run roughly along x (either
  // direction), lines of a plane are ordered by height (y, increasing), planes
  // by depth (z, increasing). Empty: an unstructured cloud.
  std::vector<std::vector<std::vector<std::uint32_t>>> planes;
};

}  // namespace interpose::reach
