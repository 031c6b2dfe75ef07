#pragma once
// The thin client library: connect, handshake, fetch (or reuse from the
// cache) the server's database, join a room, send parameter changes, receive
// everyone's, keep a replica of the room, and synthesize any avatar's pose at
// any server time. Reconnects with exponential back-off and resumes without
// re-downloading (the database is cached by then; a partial download resumes
// from its last verified chunk).
//
// Database sharing: the Clients of one process share one decoded database
// per id through a DatabaseRegistry (database_registry.h; by default the
// process-wide one). A Client takes it from there before reading its disk
// cache or downloading, offers the ids held there in its Hello (so the
// server sends no bytes), publishes what it loaded or downloaded, and waits
// for another Client's download of the same id instead of starting its own.
// database() is then the same object in every such Client; it is const and
// may be read from any thread. The Synthesizer stays per Client (it has
// per-call scratch).
//
// Threading: a Client runs on one executor and is not thread-safe; call it
// from the thread that runs that executor (typically between io.run_for()
// calls, or from its own callbacks).

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <unordered_map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include "interpose/client/clock_sync.h"
#include "interpose/client/database_cache.h"
#include "interpose/client/database_registry.h"
#include "interpose/client/synthesis.h"
#include "interpose/motion/database.h"
#include "interpose/wire/framing.h"
#include "interpose/wire/protocol.h"

namespace interpose::client {

using Milliseconds = std::chrono::milliseconds;

struct ClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 7450;
  std::string room = "lobby";
  std::string name;        // sent in Hello, for the server's logs
  std::string auth_token;
  std::filesystem::path cache_dir;  // empty: DatabaseCache::default_dir()
  // Where decoded databases are shared with the process's other Clients.
  // Null: DatabaseRegistry::process(). A registry of its own shares nothing.
  std::shared_ptr<DatabaseRegistry> registry;
  std::size_t max_frame_bytes = 4 * 1024 * 1024;  // largest accepted incoming frame
  Milliseconds ping_interval{1000};          // clock-sync pings after the initial burst
  std::uint32_t initial_pings = 5;           // quick pings right after the handshake
  Milliseconds initial_ping_spacing{10};
  std::uint32_t start_lead_ms = 50;          // own motions start this long after the estimated server now
  // Keep a replica of every other avatar (needed to synthesize them). A load
  // generator that only counts and times deliveries turns it off: updates of
  // others then go to on_update only, and room() holds this client's own.
  bool keep_replicas = true;
  // Reconnect after a lost connection, waiting reconnect_delay(backoff, u):
  // the back-off doubles from reconnect_min up to reconnect_max.
  bool reconnect = true;
  Milliseconds reconnect_min{100};
  Milliseconds reconnect_max{5000};
  // Diagnostic/test hook: sees (and may alter) each received chunk before it
  // is verified.
  std::function<void(std::uint32_t index, std::string& data)> chunk_filter;
};

// kDownloading: downloading the database, or waiting for another Client of
// the registry that downloads the same one.
// The wait before a reconnect: between half the back-off and all of it,
// u in [0, 1] picking where ("equal jitter"), so clients that lost the same
// server at once do not all come back in the same millisecond.
Milliseconds reconnect_delay(Milliseconds backoff, double u);

enum class ClientState { kIdle, kConnecting, kHandshaking, kDownloading, kJoining, kJoined, kBackoff, kStopped };
const char* to_string(ClientState state);

struct ClientStats {
  std::uint64_t database_bytes_received = 0;  // chunk payload bytes
  std::uint64_t chunks_received = 0;
  std::uint64_t chunks_corrupted = 0;         // failed verification and were re-fetched
  std::uint64_t resumed_from_chunk = 0;       // first chunk requested in the last download
  std::uint64_t databases_from_cache = 0;      // read (and verified) from the disk cache
  // Taken from the DatabaseRegistry, decoded by another Client of this
  // process (no disk read, no download; not written to this cache_dir).
  std::uint64_t databases_shared = 0;
  std::uint64_t updates_sent = 0;
  std::uint64_t updates_received = 0;
  std::uint64_t own_updates_corrected = 0;    // the server clamped one of ours: its version replaced our prediction
  std::uint64_t own_updates_rejected = 0;     // the server refused one of ours: the room never played it
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t errors_received = 0;
  std::uint64_t warnings_received = 0;
  std::uint64_t connects = 0;
  std::uint64_t checksums_matched = 0;
  std::uint64_t checksums_mismatched = 0;
  std::uint64_t checksums_unverifiable = 0;  // no local synthesis possible for that update
  std::chrono::steady_clock::time_point connect_started{}, database_ready{}, joined{};
};

struct AvatarReplica {
  std::uint32_t avatar = 0;
  bool has_update = false;
  pb::ParameterUpdate update;  // current parameters (server-validated for others)
  // The update before `update`: still played until update.start_ms (a change
  // is sent a little ahead of its start, see ClientOptions::start_lead_ms).
  bool has_previous = false;
  pb::ParameterUpdate previous;
  // Playback state, prepared from an update on its first synthesis, not on
  // receipt, and kept out of line (a PreparedMotion is ~5 KB): a load
  // generator holds a replica of every avatar in every bot and receives far
  // more updates than it renders.
  struct Prepared {
    PreparedMotion motion;
    std::string error;  // why it could not be prepared
  };
  mutable std::unique_ptr<Prepared> prepared, prepared_previous;  // null: not prepared yet
};

// How send_update places the motion in the world.
enum class SendPlacement : std::uint8_t {
  kContinue,  // where the avatar is now: root position kept, and a walk's phase; heading from the update's anchor
              // when it has one, else the current heading
  kAsGiven,   // the update's own anchor (absent: the origin)
};

class Client {
 public:
  Client(boost::asio::any_io_executor executor, ClientOptions options);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  void start();
  // Closes the connection and stops reconnecting.
  void stop();

  ClientState state() const { return state_; }
  bool joined() const { return state_ == ClientState::kJoined; }
  std::uint32_t avatar() const { return avatar_; }
  // The database in use (null before the first): shared with the other
  // Clients of the registry that use the same id, immutable.
  const motion::Database* database() const { return database_.get(); }
  const std::string& database_id() const { return database_id_; }
  const Synthesizer* synthesizer() const { return synthesizer_.get(); }

  // Every avatar of the room, this client's own included.
  const std::unordered_map<std::uint32_t, AvatarReplica>& room() const { return room_; }

  // Sends a parameter change (requires joined()). start_ms 0 becomes the
  // estimated server now + start_lead_ms, so this client and every other
  // render the same phase. With SendPlacement::kContinue the anchor is computed
  // so that the motion continues from the avatar's pose at the start
  // (Synthesizer::continuation_anchor). The update becomes this avatar's
  // replica state at once (a prediction); the server's validated version,
  // returned with the update's sequence, replaces it if it differs, and a
  // rejected update is withdrawn, so the avatar plays what the room plays
  // even when several updates are in flight.
  bool send_update(pb::ParameterUpdate update, std::string* error, SendPlacement placement = SendPlacement::kContinue);
  // Sends the digest of this client's synthesis of `avatar` at time_ms.
  bool send_checksum(std::uint32_t avatar, std::uint64_t time_ms, std::string* error);

  // Estimated server clock now, ms (requires at least one clock sample).
  double server_time_ms() const;
  const ClockSync& clock() const { return clock_; }

  // Pose of `avatar` at server time `time_ms` from its replicated parameters
  // (the previous ones before the current update's start). Prepares an
  // update on its first use (allocates then); otherwise never allocates.
  // *detail (optional) says why an update could not be prepared.
  motion::JobStatus synthesize(std::uint32_t avatar, double time_ms, motion::PoseView out,
                               std::string* detail = nullptr) const;

  const ClientStats& stats() const { return stats_; }
  // Own updates sent and not yet returned (validated) or refused by the server.
  std::size_t own_updates_in_flight() const { return pending_own_.size(); }
  const std::vector<pb::Error>& errors() const { return errors_; }
  const std::vector<pb::Warning>& warnings() const { return warnings_; }
  const std::string& last_disconnect_reason() const { return last_disconnect_reason_; }

  // Called for every update received from another avatar.
  std::function<void(const pb::ParameterUpdate&)> on_update;
  // Called on the client's executor after every change of state() (kJoined:
  // the room's snapshot is in and the client can send; kStopped: it will not
  // reconnect). It must not destroy the client.
  std::function<void(ClientState)> on_state_change;

 private:
  void set_state(ClientState state);  // and tells on_state_change
  void connect();
  void on_connected(boost::system::error_code ec);
  void do_read();
  void on_read(boost::system::error_code ec, std::size_t bytes);
  void handle(pb::Envelope& envelope);
  void handle_welcome(const pb::Welcome& welcome);
  // The manifest's database: from the registry, else the disk cache (when
  // on_disk), else a download (or a wait for another Client's).
  void acquire_database(bool on_disk);
  void wait_for_shared_database();
  void drop_database_tickets();  // the download claim, a wait, the Hello's pins
  void handle_chunk(pb::DatabaseChunk& chunk);
  void request_chunks(std::uint32_t first);
  bool finish_database(std::string bytes, bool from_cache);
  void use_database(DatabaseRegistry::DatabasePtr database);
  void join();
  void handle_joined(const pb::Joined& joined);
  void handle_checksum(const pb::PoseChecksum& checksum);
  void replace_update(AvatarReplica& replica, pb::ParameterUpdate* update);  // swaps *update in
  // Server reconciliation of our own avatar: `echo` is the validated version
  // of the pending update with its sequence; reject_own withdraws one.
  void reconcile_own(pb::ParameterUpdate* echo);
  void reject_own(std::uint32_t sequence);
  void rebuild_own();  // our replica = confirmed timeline + pending updates on top
  const PreparedMotion* prepared(const AvatarReplica& replica, bool previous, std::string* error) const;
  void send(const pb::Envelope& envelope);
  void do_write();
  void ping();
  void schedule_ping(Milliseconds after);
  void disconnect(const std::string& reason);
  std::int64_t local_us() const;

  boost::asio::any_io_executor executor_;
  ClientOptions options_;
  DatabaseCache cache_;
  std::shared_ptr<DatabaseRegistry> registry_;
  boost::asio::ip::tcp::resolver resolver_;
  std::unique_ptr<boost::asio::ip::tcp::socket> socket_;
  boost::asio::steady_timer ping_timer_;
  boost::asio::steady_timer reconnect_timer_;
  std::uint64_t generation_ = 0;  // bumps on every (re)connect; stale handlers compare it
  ClientState state_ = ClientState::kIdle;
  Milliseconds backoff_;
  std::minstd_rand jitter_;  // reconnect_delay's u

  // 16 KiB like the server's: a read holds hundreds of relayed updates, and a
  // load generator keeps one per connection (64 KiB was half of 1000 bots' RSS).
  std::array<char, 16 * 1024> read_buffer_{};
  std::unique_ptr<wire::FrameDecoder> decoder_;
  std::string pending_write_, in_flight_write_;
  bool writing_ = false;

  pb::DatabaseManifest manifest_;
  std::string download_;  // verified chunk prefix
  std::uint32_t next_chunk_ = 0;
  std::string database_id_;
  DatabaseRegistry::DatabasePtr database_;  // shared (registry), immutable
  std::unique_ptr<Synthesizer> synthesizer_;  // this Client's, over *database_
  // The registry's databases offered in the Hello, held until the Welcome so
  // that none expires before it is used.
  std::vector<DatabaseRegistry::DatabasePtr> offered_;
  DatabaseRegistry::Ticket download_claim_;  // while this Client downloads manifest_.id()
  DatabaseRegistry::Ticket database_wait_;   // while it waits for another Client's download

  std::uint32_t avatar_ = 0;
  std::unordered_map<std::uint32_t, AvatarReplica> room_;
  std::optional<pb::ParameterUpdate> own_update_;  // re-sent after a reconnect
  // Own updates: sent, not yet returned by the server (as sent, with their
  // sequence), and the timeline the room has from those it returned.
  std::uint32_t last_sequence_ = 0;
  std::deque<pb::ParameterUpdate> pending_own_;
  AvatarReplica confirmed_own_;
  ClockSync clock_;
  std::uint32_t pings_sent_ = 0;
  const std::chrono::steady_clock::time_point epoch_;
  // Handlers hold a weak reference: after destruction they see it expired and
  // touch nothing.
  std::shared_ptr<char> alive_ = std::make_shared<char>();

  ClientStats stats_;
  std::vector<pb::Error> errors_;
  std::vector<pb::Warning> warnings_;
  std::string last_disconnect_reason_;
};

}  // namespace interpose::client
