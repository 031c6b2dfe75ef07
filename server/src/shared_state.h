#pragma once
// Rooms, avatar ids and counters shared by every session (private to the
// server library). One mutex guards the rooms; fan-out happens under it so
// every member sees a room's updates in one order.
//
// Joins are announced in batches: the avatars that joined a room since its
// last announcement go out as one buffer of AvatarJoined frames,
// ServerConfig::join_announce_delay after the first of them, so a burst of
// joins makes a few broadcasts instead of one per join and member (1000
// clients joining within seconds would otherwise be 500 000 single-frame
// writes). Anything else the room sends (an update, a checksum, a leave)
// flushes the batch first, so every member still hears of an avatar before
// anything it does.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <boost/asio/any_io_executor.hpp>

#include "interpose/server/config.h"
#include "interpose/server/distributed_database.h"
#include "interpose/server/server.h"
#include "interpose/wire/protocol.h"

namespace interpose::server {

class Session;

struct Counters {
  std::atomic<std::uint64_t> clients{0}, accepted{0}, rejected_full{0}, messages_in{0}, messages_out{0},
      bytes_in{0}, bytes_out{0}, database_bytes_served{0}, updates_relayed{0}, protocol_errors{0},
      slow_consumers{0};
};

class SharedState : public std::enable_shared_from_this<SharedState> {
 public:
  // Announcements of joins run on `executor`.
  SharedState(boost::asio::any_io_executor executor, ServerConfig config,
              std::shared_ptr<const DistributedDatabase> database);

  const ServerConfig& config() const { return config_; }
  const DistributedDatabase& database() const { return *database_; }
  Counters& counters() { return counters_; }
  // Server clock: steady time since construction plus 1 s (so never 0).
  std::uint64_t now_ms() const;
  std::uint64_t now_us() const;
  std::uint32_t next_avatar_id() { return next_avatar_.fetch_add(1); }

  // Session registry (for max_clients and shutdown).
  bool add_session(const std::shared_ptr<Session>& session);
  void remove_session(Session* session);
  std::vector<std::shared_ptr<Session>> sessions();

  // Adds the session's avatar to `room`; fills *joined with the snapshot and
  // tells the other members.
  void join(const std::shared_ptr<Session>& session, const std::string& room, pb::Joined* joined);
  // Removes the avatar from its room (no-op if it is in none) and tells the others.
  void leave(Session* session, const std::string& reason);
  // Stores the (validated) update as the avatar's current state and delivers
  // it to every other member.
  void relay_update(Session* from, const pb::ParameterUpdate& update);
  void relay_checksum(Session* from, const pb::PoseChecksum& checksum);

 private:
  struct Member {
    std::weak_ptr<Session> session;
    Session* raw = nullptr;
    bool has_update = false;
    pb::ParameterUpdate last;
  };
  struct Room {
    std::unordered_map<std::uint32_t, Member> members;  // by avatar id
    std::vector<std::uint32_t> unannounced;  // joined since the last announcement, in join order
    bool announcement_scheduled = false;
  };
  // Delivers to every member but except_avatar, after the pending join announcements.
  void broadcast_locked(Room& room, std::uint32_t except_avatar, const std::shared_ptr<const std::string>& frame);
  // Sends the pending AvatarJoined frames: the whole batch to members that
  // joined before it, to each newcomer the part after its own join.
  void announce_joins_locked(Room& room);
  void announce_joins(const std::string& room_name);

  boost::asio::any_io_executor executor_;
  ServerConfig config_;
  std::shared_ptr<const DistributedDatabase> database_;
  Counters counters_;
  const std::chrono::steady_clock::time_point epoch_;
  std::atomic<std::uint32_t> next_avatar_{1};

  std::mutex sessions_mutex_;
  std::unordered_map<Session*, std::weak_ptr<Session>> sessions_;

  std::mutex rooms_mutex_;
  std::unordered_map<std::string, Room> rooms_;
};

}  // namespace interpose::server
