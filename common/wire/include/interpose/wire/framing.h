#pragma once
// Framing of Envelopes on a byte stream: protobuf's varint length-delimited
// format (google::protobuf::util::SerializeDelimitedToZeroCopyStream), decoded
// incrementally so a reader can feed whatever bytes arrived.
//
// The decoder checks the announced length against its maximum frame size
// before it buffers a single byte of the body, so a hostile length prefix
// never makes it allocate; it never buffers more than max_frame_bytes plus the
// prefix. Errors are sticky: after one, the stream is unusable (the caller
// closes the connection).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "interpose/wire/protocol.h"

namespace interpose::wire {

// Appends one frame (prefix + serialized envelope) to *out.
void append_frame(const pb::Envelope& envelope, std::string* out);
std::string encode_frame(const pb::Envelope& envelope);

class FrameDecoder {
 public:
  enum class Result { kNeedMore, kMessage, kError };

  explicit FrameDecoder(std::size_t max_frame_bytes) : max_frame_bytes_(max_frame_bytes) {}

  // Appends received bytes. Callers should drain with next() between feeds;
  // the buffer holds at most one incomplete frame after a drain.
  void feed(std::string_view bytes);
  // Decodes the next complete frame into *out. kError sets error() and
  // error_code(); kNeedMore leaves *out untouched.
  Result next(pb::Envelope* out);

  // Bytes received but not yet decoded (a partial frame after a drain).
  std::size_t buffered() const { return buffer_.size() - read_; }
  // Length announced by the partial frame's prefix, 0 when not yet known.
  std::size_t pending_frame_bytes() const { return pending_length_; }
  const std::string& error() const { return error_; }
  pb::ErrorCode error_code() const { return error_code_; }
  std::size_t max_frame_bytes() const { return max_frame_bytes_; }

 private:
  Result fail(pb::ErrorCode code, std::string why);

  std::size_t max_frame_bytes_;
  std::string buffer_;
  std::size_t read_ = 0;
  std::size_t pending_length_ = 0;
  std::string error_;
  pb::ErrorCode error_code_ = pb::ERROR_UNSPECIFIED;
};

}  // namespace interpose::wire
