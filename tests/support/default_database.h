#pragma once
// The embedded default database (common/catalog), built once per test
// process. Tests that include this link interpose::catalog.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "interpose/catalog/default_database.h"

namespace interpose::testing {

inline const motion::Database& default_database() {
  static const motion::Database database = [] {
    std::string error;
    auto built = catalog::build_default_database(nullptr, &error);
    if (!built) {  // the built-in data are broken: nothing else can run
      std::fprintf(stderr, "default database: %s\n", error.c_str());
      std::abort();
    }
    return std::move(*built);
  }();
  return database;
}

}  // namespace interpose::testing
