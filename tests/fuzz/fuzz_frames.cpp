// Fuzzes the frame decoder and the message handling behind it: arbitrary
// bytes, fed in pieces whose sizes come from the input, are decoded; every
// decoded envelope goes through what the server does with it (parameter
// validation against a database) and what a client does (synthesis of the
// validated update). Invariants: the decoder never buffers more than one
// frame's worth beyond a feed, validation leaves an update in range, and a
// synthesized pose is always a valid pose.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "interpose/client/synthesis.h"
#include "demo_database.h"
#include "interpose/server/validation.h"
#include "interpose/wire/framing.h"

namespace {
const interpose::motion::Database& database() {
  static const interpose::motion::Database db = interpose::test::make_demo_database(2, 4);
  return db;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace interpose;
  if (size == 0) return 0;
  static const client::Synthesizer synthesizer(database());
  static const server::ServerConfig config;
  constexpr std::size_t kMaxFrame = 4096;
  wire::FrameDecoder decoder(kMaxFrame);
  const std::size_t piece = 1 + data[0] % 64;
  motion::Pose pose(database().skeleton().segment_count());
  pb::Envelope envelope;
  for (std::size_t at = 1; at < size; at += piece) {
    const std::size_t n = std::min(piece, size - at);
    decoder.feed(std::string_view(reinterpret_cast<const char*>(data + at), n));
    for (;;) {
      const auto result = decoder.next(&envelope);
      if (result == wire::FrameDecoder::Result::kError) {
        if (decoder.error().empty()) std::abort();
        return 0;
      }
      if (result == wire::FrameDecoder::Result::kNeedMore) break;
      if (!envelope.has_update()) continue;
      pb::ParameterUpdate update = envelope.update();
      const auto validation = server::validate_update(database(), config, 7, 100000, &update);
      if (!validation.ok()) {
        if (validation.error.empty()) std::abort();
        continue;
      }
      if (update.avatar() != 7) std::abort();  // the server owns the id
      if (update.start_ms() + config.max_start_lag_ms < 100000 || update.start_ms() > 100000 + config.max_start_lead_ms)
        std::abort();
      if (synthesizer.synthesize(update, 100500.0, pose.view()) && motion::validate_pose(pose.view()) != nullptr)
        std::abort();  // synthesis succeeded but produced an invalid pose
    }
    if (decoder.buffered() > kMaxFrame + 10 + 64) std::abort();
  }
  return 0;
}
