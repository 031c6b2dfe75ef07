#pragma once
// Validation of a client's ParameterUpdate before it is relayed. The server
// owns the avatar id and the start time: it overwrites the sender's avatar
// field and sets start_ms (0 = now; otherwise clamped into
// [now - max_start_lag_ms, now + max_start_lead_ms]). Values outside the
// database grid's range are clamped and reported as warnings: a ReachPose
// target to the box of the 3-D wire::kReachGridName grid, a ReachMotion
// target to the box of the 3-D wire::kReachMotionGridName grid (the grids the
// clients synthesize them from; a missing one is an error). Structurally
// wrong updates (no kind, unknown grid, wrong value count) are rejected with
// an error, and so is Write text the stroke alphabet cannot write: empty,
// longer than max_text_length, a byte other than a space or a character
// writing::find_glyph draws (the error names it and its index), or spaces
// only (writing::layout_text draws nothing). The Anchor's position and heading are clamped
// like any coordinate; a phase beyond 65535 is an error. Quantized integers cannot be non-finite; clients
// reject non-finite floats when they quantize (wire/quantize.h).

#include <cstdint>
#include <string>
#include <vector>

#include "interpose/motion/database.h"
#include "interpose/server/config.h"
#include "interpose/wire/protocol.h"

namespace interpose::server {

// Helix.turns_cturn range: [1, this] (a hand path of up to 20 turns).
inline constexpr std::uint32_t kMaxHelixTurnsCturn = 2000;

struct ValidationWarning {
  pb::WarningCode code = pb::WARNING_UNSPECIFIED;
  std::string message;
};

struct ValidationResult {
  std::string error;  // empty: accepted (possibly modified)
  std::vector<ValidationWarning> warnings;
  bool ok() const { return error.empty(); }
  // A value the synthesis uses was changed (clamped parameter or start
  // time): the sender must learn the relayed version, or its own synthesis
  // would differ from everyone else's.
  bool modified() const {
    for (const ValidationWarning& w : warnings)
      if (w.code == pb::WARNING_PARAMETER_CLAMPED || w.code == pb::WARNING_START_TIME_CLAMPED) return true;
    return false;
  }
};

ValidationResult validate_update(const motion::Database& database, const ServerConfig& config,
                                 std::uint32_t avatar, std::uint64_t now_ms, pb::ParameterUpdate* update);

}  // namespace interpose::server
