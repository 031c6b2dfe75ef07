// Fuzzes client synthesis on the embedded default database (every kind has
// its runtime there): the input is a ParameterUpdate as a client would send
// it, plus three times. The server's validation runs first, as in the real
// path; then the client prepares the update and evaluates it. Invariants: a
// failed prepare says why; a prepared update evaluates at any finite time to
// a valid pose, the same bytes every time it is asked (no state leaks between
// calls); a continuation from it can be computed or says why.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "interpose/catalog/default_database.h"
#include "interpose/client/synthesis.h"
#include "interpose/server/validation.h"

namespace {
const interpose::motion::Database& database() {
  static const interpose::motion::Database db = [] {
    std::string error;
    auto built = interpose::catalog::build_default_database(nullptr, &error);
    if (!built) std::abort();
    return std::move(*built);
  }();
  return db;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace interpose;
  constexpr std::size_t kTimes = 3 * sizeof(std::int32_t);
  if (size < kTimes) return 0;
  static const client::Synthesizer synthesizer(database());
  static const server::ServerConfig config;
  constexpr std::uint64_t kNow = 1'000'000;
  pb::ParameterUpdate update;
  if (!update.ParseFromArray(data + kTimes, static_cast<int>(size - kTimes))) return 0;
  const auto validation = server::validate_update(database(), config, 7, kNow, &update);
  if (!validation.ok()) return 0;
  client::PreparedMotion prepared;
  std::string error;
  if (!synthesizer.prepare(update, &prepared, &error)) {
    if (error.empty()) std::abort();
    return 0;
  }
  const std::size_t segments = database().skeleton().segment_count();
  motion::Pose pose(segments), again(segments);
  for (std::size_t k = 0; k < 3; ++k) {
    std::int32_t offset_ms;
    std::memcpy(&offset_ms, data + k * sizeof offset_ms, sizeof offset_ms);
    const double t = static_cast<double>(update.start_ms()) + offset_ms;
    if (!synthesizer.evaluate(prepared, t, pose.view())) std::abort();
    if (motion::validate_pose(pose.view()) != nullptr) std::abort();
    if (!synthesizer.evaluate(prepared, t, again.view())) std::abort();
    if (std::memcmp(pose.view().data, again.view().data, pose.view().floats().size_bytes()) != 0) std::abort();
  }
  pb::ParameterUpdate next;
  next.mutable_walk()->set_slope_cdeg(350);
  pb::Anchor anchor;
  if (!synthesizer.continuation_anchor(prepared, static_cast<double>(update.start_ms()) + 1234.0, next, std::nullopt,
                                       &anchor, &error) &&
      error.empty())
    std::abort();
  return 0;
}
