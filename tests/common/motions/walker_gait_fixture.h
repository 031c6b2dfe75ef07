#pragma once
// The built-in synthetic gait database, built once per test executable.

#include <stdexcept>
#include <string>

#include "interpose/motion/database.h"
#include "interpose/motions/synthetic_walker.h"

namespace interpose::testing {

struct WalkerGaitSet {
  motions::GaitGridReport report;
  motion::Database database;
};

inline const WalkerGaitSet& walker_gait_set() {
  static const WalkerGaitSet set = [] {
    motions::GaitGridReport report;
    std::string error;
    auto db = motions::synthetic_gait_database(&report, &error);
    if (!db) throw std::runtime_error(error);
    return WalkerGaitSet{std::move(report), std::move(*db)};
  }();
  return set;
}

}  // namespace interpose::testing
