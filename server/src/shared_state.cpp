#include "shared_state.h"

#include <boost/asio/steady_timer.hpp>
#include <spdlog/spdlog.h>

#include "interpose/wire/framing.h"
#include "interpose/wire/quantize.h"
#include "session.h"

namespace interpose::server {

SharedState::SharedState(boost::asio::any_io_executor executor, ServerConfig config,
                         std::shared_ptr<const DistributedDatabase> database)
    : executor_(std::move(executor)),
      config_(std::move(config)),
      database_(std::move(database)),
      // The clock starts at 1 s, never 0: start_ms 0 means "now" on the wire.
      epoch_(std::chrono::steady_clock::now() - std::chrono::seconds(1)) {}

std::uint64_t SharedState::now_ms() const {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - epoch_).count());
}

std::uint64_t SharedState::now_us() const {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - epoch_).count());
}

bool SharedState::add_session(const std::shared_ptr<Session>& session) {
  std::lock_guard lock(sessions_mutex_);
  if (sessions_.size() >= config_.max_clients) return false;
  sessions_.emplace(session.get(), session);
  counters_.clients.store(sessions_.size(), std::memory_order_relaxed);
  return true;
}

void SharedState::remove_session(Session* session) {
  std::lock_guard lock(sessions_mutex_);
  sessions_.erase(session);
  counters_.clients.store(sessions_.size(), std::memory_order_relaxed);
}

std::vector<std::shared_ptr<Session>> SharedState::sessions() {
  std::lock_guard lock(sessions_mutex_);
  std::vector<std::shared_ptr<Session>> out;
  for (auto& [raw, weak] : sessions_)
    if (auto s = weak.lock()) out.push_back(std::move(s));
  return out;
}

void SharedState::broadcast_locked(Room& room, std::uint32_t except_avatar,
                                   const std::shared_ptr<const std::string>& frame) {
  announce_joins_locked(room);  // members hear of a newcomer before of anything it does
  for (auto& [id, member] : room.members)
    if (id != except_avatar) member.raw->deliver(frame);
}

void SharedState::join(const std::shared_ptr<Session>& session, const std::string& room_name, pb::Joined* joined) {
  std::lock_guard lock(rooms_mutex_);
  Room& room = rooms_[room_name];
  joined->set_room(room_name);
  joined->set_avatar(session->avatar());
  for (const auto& [id, member] : room.members) {
    joined->add_members(id);
    if (member.has_update) *joined->add_snapshot() = member.last;
  }
  pb::Envelope reply;
  *reply.mutable_joined() = *joined;
  // Queued under the lock: every relay to the new member comes after it.
  session->deliver(std::make_shared<const std::string>(wire::encode_frame(reply)));

  room.members.emplace(session->avatar(), Member{session, session.get(), false, {}});
  room.unannounced.push_back(session->avatar());
  if (!room.announcement_scheduled) {  // a delay <= 0 expires at once: the next event-loop turn
    room.announcement_scheduled = true;
    auto timer = std::make_shared<boost::asio::steady_timer>(executor_, config_.join_announce_delay);
    timer->async_wait([self = shared_from_this(), room_name, timer](boost::system::error_code) {
      self->announce_joins(room_name);
    });
  }
  session->room = room_name;
  session->in_room = true;
}

void SharedState::announce_joins(const std::string& room_name) {
  std::lock_guard lock(rooms_mutex_);
  auto it = rooms_.find(room_name);
  if (it == rooms_.end()) return;
  it->second.announcement_scheduled = false;
  announce_joins_locked(it->second);
}

void SharedState::announce_joins_locked(Room& room) {
  if (room.unannounced.empty()) return;
  std::string frames;
  struct Position {
    std::size_t end;      // of the newcomer's own frame in the batch
    std::uint32_t after;  // frames after it
  };
  std::unordered_map<std::uint32_t, Position> newcomers;
  pb::Envelope announce;
  const auto count = static_cast<std::uint32_t>(room.unannounced.size());
  for (std::uint32_t k = 0; k < count; ++k) {
    announce.mutable_avatar_joined()->set_avatar(room.unannounced[k]);
    wire::append_frame(announce, &frames);
    newcomers.emplace(room.unannounced[k], Position{frames.size(), count - 1 - k});
  }
  room.unannounced.clear();
  const auto batch = std::make_shared<const std::string>(std::move(frames));
  for (auto& [id, member] : room.members) {
    const auto own = newcomers.find(id);
    if (own == newcomers.end()) {
      member.raw->deliver(batch, count);
    } else if (own->second.after > 0) {  // its snapshot listed those before it
      member.raw->deliver(std::make_shared<const std::string>(batch->substr(own->second.end)), own->second.after);
    }
  }
}

void SharedState::leave(Session* session, const std::string& reason) {
  std::lock_guard lock(rooms_mutex_);
  if (!session->in_room) return;
  session->in_room = false;
  auto it = rooms_.find(session->room);
  if (it == rooms_.end()) return;
  Room& room = it->second;
  room.members.erase(session->avatar());
  pb::Envelope announce;
  announce.mutable_avatar_left()->set_avatar(session->avatar());
  announce.mutable_avatar_left()->set_reason(reason);
  broadcast_locked(room, 0, std::make_shared<const std::string>(wire::encode_frame(announce)));
  if (room.members.empty()) rooms_.erase(it);
}

void SharedState::relay_update(Session* from, const pb::ParameterUpdate& update) {
  pb::Envelope envelope;
  *envelope.mutable_update() = update;
  // One immutable buffer for the whole room.
  auto frame = std::make_shared<const std::string>(wire::encode_frame(envelope));
  std::lock_guard lock(rooms_mutex_);
  if (!from->in_room) return;
  auto it = rooms_.find(from->room);
  if (it == rooms_.end()) return;
  auto member = it->second.members.find(from->avatar());
  if (member != it->second.members.end()) {
    // The snapshot holds the resolved anchor: a late joiner has no history.
    pb::ParameterUpdate resolved = update;
    if (member->second.has_update) wire::carry_anchor(member->second.last, &resolved);
    member->second.has_update = true;
    member->second.last = std::move(resolved);
  }
  counters_.updates_relayed.fetch_add(1, std::memory_order_relaxed);
  broadcast_locked(it->second, from->avatar(), frame);
}

void SharedState::relay_checksum(Session* from, const pb::PoseChecksum& checksum) {
  pb::Envelope envelope;
  *envelope.mutable_pose_checksum() = checksum;
  auto frame = std::make_shared<const std::string>(wire::encode_frame(envelope));
  std::lock_guard lock(rooms_mutex_);
  if (!from->in_room) return;
  auto it = rooms_.find(from->room);
  if (it == rooms_.end()) return;
  broadcast_locked(it->second, from->avatar(), frame);
}

}  // namespace interpose::server
