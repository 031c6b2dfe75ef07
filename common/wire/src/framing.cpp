#include "interpose/wire/framing.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>

namespace interpose::wire {

void append_frame(const pb::Envelope& envelope, std::string* out) {
  google::protobuf::io::StringOutputStream stream(out);
  // Only fails when the message exceeds protobuf's 2 GiB limit, which no
  // envelope of ours can (the server checks database sizes at load).
  google::protobuf::util::SerializeDelimitedToZeroCopyStream(envelope, &stream);
}

std::string encode_frame(const pb::Envelope& envelope) {
  std::string out;
  append_frame(envelope, &out);
  return out;
}

void FrameDecoder::feed(std::string_view bytes) {
  if (!error_.empty()) return;
  if (read_ > 0 && read_ == buffer_.size()) {
    buffer_.clear();
    read_ = 0;
  } else if (read_ > 4096 && read_ * 2 > buffer_.size()) {
    buffer_.erase(0, read_);
    read_ = 0;
  }
  buffer_.append(bytes.data(), bytes.size());
}

FrameDecoder::Result FrameDecoder::fail(pb::ErrorCode code, std::string why) {
  error_code_ = code;
  error_ = std::move(why);
  buffer_.clear();
  read_ = 0;
  return Result::kError;
}

FrameDecoder::Result FrameDecoder::next(pb::Envelope* out) {
  if (!error_.empty()) return Result::kError;
  const std::size_t available = buffer_.size() - read_;
  if (available == 0) return Result::kNeedMore;
  const auto* data = reinterpret_cast<const std::uint8_t*>(buffer_.data() + read_);
  google::protobuf::io::CodedInputStream input(data, static_cast<int>(std::min<std::size_t>(available, 1u << 30)));
  std::uint32_t length = 0;
  if (!input.ReadVarint32(&length)) {
    // A varint32 prefix takes at most 5 bytes (10 with sign extension).
    if (available >= 10) return fail(pb::ERROR_MALFORMED_FRAME, "frame length prefix is not a valid varint");
    return Result::kNeedMore;
  }
  if (length > max_frame_bytes_)
    return fail(pb::ERROR_FRAME_TOO_LARGE, "frame of " + std::to_string(length) + " bytes exceeds the limit of " +
                                               std::to_string(max_frame_bytes_) + " bytes");
  const std::size_t prefix = static_cast<std::size_t>(input.CurrentPosition());
  if (available - prefix < length) {
    pending_length_ = length;
    return Result::kNeedMore;
  }
  pending_length_ = 0;
  if (!out->ParseFromArray(data + prefix, static_cast<int>(length)))
    return fail(pb::ERROR_MALFORMED_FRAME,
                "frame of " + std::to_string(length) + " bytes is not a valid protobuf Envelope");
  read_ += prefix + length;
  if (read_ == buffer_.size()) {
    buffer_.clear();
    read_ = 0;
  }
  return Result::kMessage;
}

}  // namespace interpose::wire
