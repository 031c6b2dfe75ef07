#pragma once
// Parameter scenarios for headless clients (interpose-client): a seeded
// sequence of parameter changes. "reach" picks random targets inside the
// database's reach grid, "wave" random amplitudes of its "wave" grid (a
// generic message), "walk" slope and heading changes, "write" words to write
// on a board, "mixed" cycles through all four. Kinds whose grid the database
// lacks fall back to the first grid of the database (generic message).

#include <cstdint>
#include <random>
#include <string>

#include "interpose/motion/database.h"
#include "interpose/wire/protocol.h"

namespace interpose::client {

class Scenario {
 public:
  // name: reach | wave | walk | write | mixed. Unknown names fail.
  static bool Valid(const std::string& name);
  Scenario(std::string name, std::uint32_t seed) : name_(std::move(name)), rng_(seed) {}
  pb::ParameterUpdate next(const motion::Database& database);

 private:
  pb::ParameterUpdate make(const std::string& kind, const motion::Database& database);
  std::string name_;
  std::mt19937 rng_;
  std::uint32_t step_ = 0;
};

}  // namespace interpose::client
