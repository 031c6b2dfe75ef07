#pragma once
// Parameter scenarios for headless clients (interpose-client): a seeded
// sequence of parameter changes.
//  - reach         static reach poses to random targets inside the database's reach grid;
//  - reach-motion  reach motions (rest -> reach -> return) to random targets in the reach-motion grid;
//  - walk          random slopes in the walk grid, and every other change a new heading;
//  - write         words written on a board in front of the figure;
//  - helix         helical hand paths around random centres;
//  - generic       random parameters of a random grid (Generic message);
//  - mixed         cycles through all of the above.
// A kind whose grid the database lacks becomes a generic message over the
// database's first grid. Headings travel in the update's Anchor; positions
// are left to the client (SendPlacement::kContinue).

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

#include "interpose/motion/database.h"
#include "interpose/wire/protocol.h"

namespace interpose::client {

class Scenario {
 public:
  // Unknown names fail.
  static bool Valid(std::string_view name);
  static const char* Names();  // "reach | reach-motion | ..." for help texts
  Scenario(std::string name, std::uint32_t seed) : name_(std::move(name)), rng_(seed) {}
  pb::ParameterUpdate next(const motion::Database& database);

 private:
  pb::ParameterUpdate make(std::string_view kind, const motion::Database& database);
  pb::ParameterUpdate generic(const motion::Database& database, std::size_t grid);
  std::string name_;
  std::mt19937 rng_;
  std::uint32_t step_ = 0;
};

}  // namespace interpose::client
