#include "interpose/client/client.h"

#include <algorithm>
#include <cmath>

#include <boost/asio/connect.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <spdlog/spdlog.h>

#include "interpose/wire/database_codec.h"
#include "interpose/wire/digest.h"
#include "interpose/wire/quantize.h"

namespace interpose::client {

namespace asio = boost::asio;
using boost::system::error_code;

const char* to_string(ClientState state) {
  switch (state) {
    case ClientState::kIdle: return "idle";
    case ClientState::kConnecting: return "connecting";
    case ClientState::kHandshaking: return "handshaking";
    case ClientState::kDownloading: return "downloading";
    case ClientState::kJoining: return "joining";
    case ClientState::kJoined: return "joined";
    case ClientState::kBackoff: return "backoff";
    case ClientState::kStopped: return "stopped";
  }
  return "?";
}

Client::Client(asio::any_io_executor executor, ClientOptions options)
    : executor_(executor),
      options_(std::move(options)),
      cache_(options_.cache_dir.empty() ? DatabaseCache::default_dir() : options_.cache_dir),
      registry_(options_.registry ? options_.registry : DatabaseRegistry::process()),
      resolver_(executor),
      ping_timer_(executor),
      reconnect_timer_(executor),
      backoff_(options_.reconnect_min),
      jitter_(std::random_device{}()),
      epoch_(std::chrono::steady_clock::now()) {}

Client::~Client() {
  alive_.reset();
  state_ = ClientState::kStopped;
  error_code ec;
  if (socket_) socket_->close(ec);
  ping_timer_.cancel();
  reconnect_timer_.cancel();
  resolver_.cancel();
}

Milliseconds reconnect_delay(Milliseconds backoff, double u) {
  const auto half = backoff / 2;
  return half + Milliseconds(std::llround(static_cast<double>((backoff - half).count()) * std::clamp(u, 0.0, 1.0)));
}

void Client::set_state(ClientState state) {
  state_ = state;
  if (on_state_change) on_state_change(state);
}

std::int64_t Client::local_us() const {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - epoch_).count();
}

void Client::start() {
  if (state_ != ClientState::kIdle && state_ != ClientState::kStopped) return;
  connect();
}

void Client::stop() {
  set_state(ClientState::kStopped);
  ++generation_;
  error_code ec;
  if (socket_) socket_->close(ec);
  ping_timer_.cancel();
  reconnect_timer_.cancel();
  drop_database_tickets();
}

void Client::connect() {
  ++generation_;
  set_state(ClientState::kConnecting);
  stats_.connect_started = std::chrono::steady_clock::now();
  ++stats_.connects;
  decoder_ = std::make_unique<wire::FrameDecoder>(options_.max_frame_bytes);
  pending_write_.clear();
  writing_ = false;
  socket_ = std::make_unique<asio::ip::tcp::socket>(executor_);
  resolver_.async_resolve(
      options_.host, std::to_string(options_.port),
      [this, g = std::weak_ptr<char>(alive_), gen = generation_](error_code ec,
                                                                 asio::ip::tcp::resolver::results_type results) {
        if (g.expired() || gen != generation_) return;
        if (ec) return disconnect("resolve " + options_.host + ": " + ec.message());
        asio::async_connect(*socket_, results,
                            [this, g, gen](error_code connect_ec, const asio::ip::tcp::endpoint&) {
                              if (g.expired() || gen != generation_) return;
                              on_connected(connect_ec);
                            });
      });
}

void Client::on_connected(error_code ec) {
  if (ec) return disconnect("connect: " + ec.message());
  error_code ignored;
  socket_->set_option(asio::ip::tcp::no_delay(true), ignored);
  set_state(ClientState::kHandshaking);
  pb::Envelope hello;
  pb::Hello* h = hello.mutable_hello();
  h->set_protocol_version(wire::kProtocolVersion);
  h->set_auth_token(options_.auth_token);
  h->set_client_name(options_.name);
  // The database already loaded (reconnect), any this process holds, anything
  // in the disk cache; each once.
  auto offer = [h](const std::string& id) {
    if (std::find(h->cached_database_ids().begin(), h->cached_database_ids().end(), id) ==
        h->cached_database_ids().end())
      h->add_cached_database_ids(id);
  };
  if (!database_id_.empty()) offer(database_id_);
  offered_.clear();
  for (auto& [id, database] : registry_->live()) {
    offer(id);
    offered_.push_back(std::move(database));
  }
  for (const std::string& id : cache_.ids()) offer(id);
  send(hello);
  do_read();
}

// ---- I/O --------------------------------------------------------------------

void Client::do_read() {
  socket_->async_read_some(asio::buffer(read_buffer_),
                           [this, g = std::weak_ptr<char>(alive_), gen = generation_](error_code ec, std::size_t n) {
                             if (g.expired() || gen != generation_) return;
                             on_read(ec, n);
                           });
}

void Client::on_read(error_code ec, std::size_t bytes) {
  if (ec) {
    std::string reason = ec == asio::error::eof ? "closed by the server" : "read: " + ec.message();
    if (!errors_.empty() && errors_.back().fatal()) reason += " (" + errors_.back().message() + ")";
    return disconnect(reason);
  }
  stats_.bytes_received += bytes;
  decoder_->feed(std::string_view(read_buffer_.data(), bytes));
  pb::Envelope envelope;
  const std::uint64_t gen = generation_;
  for (;;) {
    const auto result = decoder_->next(&envelope);
    if (result == wire::FrameDecoder::Result::kNeedMore) break;
    if (result == wire::FrameDecoder::Result::kError) return disconnect("bad frame from the server: " + decoder_->error());
    handle(envelope);
    if (gen != generation_) return;  // handle() disconnected
  }
  do_read();
}

void Client::send(const pb::Envelope& envelope) {
  const std::size_t before = pending_write_.size();
  wire::append_frame(envelope, &pending_write_);
  stats_.bytes_sent += pending_write_.size() - before;
  if (!writing_) do_write();
}

void Client::do_write() {
  if (pending_write_.empty() || !socket_) {
    writing_ = false;
    return;
  }
  writing_ = true;
  in_flight_write_.swap(pending_write_);
  pending_write_.clear();
  asio::async_write(*socket_, asio::buffer(in_flight_write_),
                    [this, g = std::weak_ptr<char>(alive_), gen = generation_](error_code ec, std::size_t) {
                      if (g.expired() || gen != generation_) return;
                      if (ec) return disconnect("write: " + ec.message());
                      do_write();
                    });
}

void Client::disconnect(const std::string& reason) {
  if (state_ == ClientState::kStopped) return;
  last_disconnect_reason_ = reason;
  spdlog::info("event=client_disconnect name={} avatar={} reason=\"{}\"", options_.name, avatar_, reason);
  ++generation_;
  error_code ec;
  if (socket_) socket_->close(ec);
  ping_timer_.cancel();
  writing_ = false;
  room_.clear();
  avatar_ = 0;
  drop_database_tickets();  // another Client may download meanwhile
  if (!options_.reconnect) {
    set_state(ClientState::kStopped);
    return;
  }
  set_state(ClientState::kBackoff);
  reconnect_timer_.expires_after(reconnect_delay(backoff_, std::uniform_real_distribution<double>(0.0, 1.0)(jitter_)));
  backoff_ = std::min(backoff_ * 2, options_.reconnect_max);
  reconnect_timer_.async_wait([this, g = std::weak_ptr<char>(alive_), gen = generation_](error_code wait_ec) {
    if (wait_ec || g.expired() || gen != generation_) return;
    connect();
  });
}

// ---- protocol -----------------------------------------------------------------

void Client::handle(pb::Envelope& envelope) {
  switch (envelope.body_case()) {
    case pb::Envelope::kWelcome: handle_welcome(envelope.welcome()); break;
    case pb::Envelope::kDatabaseChunk: handle_chunk(*envelope.mutable_database_chunk()); break;
    case pb::Envelope::kJoined: handle_joined(envelope.joined()); break;
    case pb::Envelope::kAvatarJoined: {
      if (!options_.keep_replicas) break;
      AvatarReplica& r = room_[envelope.avatar_joined().avatar()];
      r.avatar = envelope.avatar_joined().avatar();
      break;
    }
    case pb::Envelope::kAvatarLeft: room_.erase(envelope.avatar_left().avatar()); break;
    case pb::Envelope::kUpdate: {
      if (envelope.update().avatar() == avatar_) {
        // The server's validated version of one of ours (the others get it
        // without the sequence).
        reconcile_own(envelope.mutable_update());
        break;
      }
      ++stats_.updates_received;
      if (!options_.keep_replicas) {
        if (on_update) on_update(envelope.update());
        break;
      }
      AvatarReplica& r = room_[envelope.update().avatar()];
      r.avatar = envelope.update().avatar();
      replace_update(r, envelope.mutable_update());  // no copy; the envelope is parsed into again
      if (on_update) on_update(r.update);
      break;
    }
    case pb::Envelope::kPoseChecksum: handle_checksum(envelope.pose_checksum()); break;
    case pb::Envelope::kPing: {
      pb::Envelope pong;
      pong.mutable_pong()->set_client_time_us(envelope.ping().client_time_us());
      send(pong);
      break;
    }
    case pb::Envelope::kPong:
      clock_.add_sample(static_cast<std::int64_t>(envelope.pong().client_time_us()), envelope.pong().server_time_us(),
                        local_us());
      break;
    case pb::Envelope::kError:
      ++stats_.errors_received;
      if (envelope.error().update_sequence() != 0) reject_own(envelope.error().update_sequence());
      spdlog::warn("event=server_error name={} code={} fatal={} message=\"{}\"", options_.name,
                   pb::ErrorCode_Name(envelope.error().code()), envelope.error().fatal(), envelope.error().message());
      errors_.push_back(envelope.error());
      break;
    case pb::Envelope::kWarning:
      ++stats_.warnings_received;
      warnings_.push_back(envelope.warning());
      break;
    default:
      spdlog::warn("event=unexpected_message name={} field={}", options_.name, static_cast<int>(envelope.body_case()));
      break;
  }
}

void Client::handle_welcome(const pb::Welcome& welcome) {
  if (welcome.protocol_version() != wire::kProtocolVersion)
    return disconnect("server speaks protocol version " + std::to_string(welcome.protocol_version()));
  manifest_ = welcome.manifest();
  // Clock sync: a burst now, then a slow pace.
  pings_sent_ = 0;
  ping();
  if (database_ && database_id_ == manifest_.id()) {
    offered_.clear();
    join();
    return;
  }
  acquire_database(welcome.database_cached());
}

void Client::acquire_database(bool on_disk) {
  const std::string& id = manifest_.id();
  DatabaseRegistry::DatabasePtr shared = registry_->find(id);
  offered_.clear();  // after the look-up: what was offered is in use or unused
  if (shared) {
    ++stats_.databases_shared;
    use_database(std::move(shared));
    return;
  }
  if (on_disk) {
    if (auto bytes = cache_.load(id)) {
      finish_database(std::move(*bytes), true);  // joins, or disconnected: the entry is unusable
      return;
    }
    // Unreadable or gone cache entry: a download.
  }
  // One download per registry: another Client downloading id is waited for.
  if (!download_claim_ || download_claim_.id() != id) download_claim_ = registry_->claim(id);
  if (!download_claim_) {
    wait_for_shared_database();
    return;
  }
  // Resume: keep the longest prefix of whole chunks that verifies.
  download_ = cache_.load_partial(manifest_.id());
  std::uint32_t verified = 0;
  const std::size_t chunk = manifest_.chunk_size();
  while (verified < manifest_.chunk_count() && chunk > 0 && download_.size() >= (verified + 1) * chunk &&
         wire::sha256_bytes(std::string_view(download_).substr(verified * chunk, chunk)) ==
             manifest_.chunk_sha256(static_cast<int>(verified)))
    ++verified;
  download_.resize(static_cast<std::size_t>(verified) * chunk);
  if (verified > 0) {
    std::string error;
    cache_.store_partial(manifest_.id(), download_, &error);
  } else {
    cache_.remove_partial(manifest_.id());
  }
  set_state(ClientState::kDownloading);
  stats_.resumed_from_chunk = verified;
  if (verified == manifest_.chunk_count()) {
    finish_database(std::move(download_), false);
    return;
  }
  request_chunks(verified);
}

void Client::request_chunks(std::uint32_t first) {
  next_chunk_ = first;
  pb::Envelope request;
  request.mutable_database_request()->set_id(manifest_.id());
  request.mutable_database_request()->set_first_chunk(first);
  send(request);
}

void Client::handle_chunk(pb::DatabaseChunk& chunk) {
  if (state_ != ClientState::kDownloading || chunk.index() != next_chunk_) return;  // stale (before a re-request)
  ++stats_.chunks_received;
  stats_.database_bytes_received += chunk.data().size();
  if (options_.chunk_filter) options_.chunk_filter(chunk.index(), *chunk.mutable_data());
  if (chunk.index() >= static_cast<std::uint32_t>(manifest_.chunk_sha256_size()) ||
      wire::sha256_bytes(chunk.data()) != manifest_.chunk_sha256(static_cast<int>(chunk.index()))) {
    ++stats_.chunks_corrupted;
    spdlog::warn("event=chunk_corrupted name={} chunk={} action=refetch", options_.name, chunk.index());
    request_chunks(chunk.index());
    return;
  }
  download_ += chunk.data();
  std::string error;
  if (!cache_.append_partial(manifest_.id(), chunk.data(), &error))
    spdlog::warn("event=cache_error name={} error=\"{}\"", options_.name, error);
  ++next_chunk_;
  if (next_chunk_ == manifest_.chunk_count()) finish_database(std::move(download_), false);
}

bool Client::finish_database(std::string bytes, bool from_cache) {
  // DatabaseCache::load verified a cached database's SHA-256 already.
  if (!from_cache && wire::sha256_bytes(bytes) != manifest_.id()) {
    cache_.remove_partial(manifest_.id());
    disconnect("downloaded database does not match its SHA-256");
    return false;
  }
  std::string error;
  auto database = wire::parse_database(bytes, &error);
  if (!database) {
    cache_.remove_partial(manifest_.id());
    disconnect("database rejected: " + error);
    return false;
  }
  if (!from_cache) {
    if (!cache_.store(manifest_.id(), bytes, &error))
      spdlog::warn("event=cache_error name={} error=\"{}\"", options_.name, error);
    cache_.remove_partial(manifest_.id());
  } else {
    ++stats_.databases_from_cache;
  }
  // Verified and validated: shared from now on (an object published
  // meanwhile by another Client wins, so that all use one).
  use_database(registry_->publish(manifest_.id(), std::make_shared<const motion::Database>(std::move(*database))));
  download_claim_.reset();  // after publishing: the waiters find it
  return true;
}

void Client::use_database(DatabaseRegistry::DatabasePtr database) {
  for (auto& [id, replica] : room_) replica.prepared.reset(), replica.prepared_previous.reset();  // for the old database
  synthesizer_.reset();
  database_ = std::move(database);
  database_id_ = manifest_.id();
  synthesizer_ = std::make_unique<Synthesizer>(*database_);
  stats_.database_ready = std::chrono::steady_clock::now();
  join();
}

void Client::wait_for_shared_database() {
  set_state(ClientState::kDownloading);
  database_wait_ = registry_->wait(manifest_.id(), executor_, [this, g = std::weak_ptr<char>(alive_), gen = generation_] {
    if (g.expired() || gen != generation_ || state_ != ClientState::kDownloading) return;
    database_wait_.reset();
    acquire_database(false);  // published (find), or that download was abandoned (claim it)
  });
}

void Client::drop_database_tickets() {
  download_claim_.reset();
  database_wait_.reset();
  offered_.clear();
}

void Client::join() {
  set_state(ClientState::kJoining);
  pb::Envelope join;
  join.mutable_join()->set_room(options_.room);
  send(join);
}

void Client::handle_joined(const pb::Joined& joined) {
  avatar_ = joined.avatar();
  room_.clear();
  // A new session: the room knows nothing of our avatar, and updates in
  // flight on the old connection are lost.
  pending_own_.clear();
  confirmed_own_ = AvatarReplica{};
  if (options_.keep_replicas) {
    for (std::uint32_t id : joined.members()) room_[id].avatar = id;
    for (const pb::ParameterUpdate& u : joined.snapshot()) {
      AvatarReplica& r = room_[u.avatar()];
      r.avatar = u.avatar();
      pb::ParameterUpdate copy = u;
      replace_update(r, &copy);
    }
  }
  AvatarReplica& self = room_[avatar_];
  self.avatar = avatar_;
  if (own_update_) {  // our replica survives the reconnect, so the resumed motion continues from it
    pb::ParameterUpdate copy = *own_update_;
    replace_update(self, &copy);
  }
  state_ = ClientState::kJoined;  // observers hear of it once the resume below went out
  stats_.joined = std::chrono::steady_clock::now();
  backoff_ = options_.reconnect_min;
  if (own_update_) {  // resume after a reconnect: the room learns our state again
    pb::ParameterUpdate again = *own_update_;
    again.set_start_ms(0);
    std::string error;
    send_update(std::move(again), &error);
  }
  if (on_state_change) on_state_change(state_);
}

void Client::handle_checksum(const pb::PoseChecksum& checksum) {
  if (!database_) return;
  motion::Pose pose(database_->skeleton().segment_count());
  if (!synthesize(checksum.avatar(), static_cast<double>(checksum.time_ms()), pose.view())) {
    ++stats_.checksums_unverifiable;
    return;
  }
  if (wire::pose_digest(pose.view().floats()) == checksum.digest())
    ++stats_.checksums_matched;
  else
    ++stats_.checksums_mismatched;
}

// ---- API ----------------------------------------------------------------------

bool Client::send_update(pb::ParameterUpdate update, std::string* error, SendPlacement placement) {
  if (state_ != ClientState::kJoined) {
    if (error) *error = std::string("cannot send an update while ") + to_string(state_);
    return false;
  }
  if (update.kind_case() == pb::ParameterUpdate::KIND_NOT_SET) {
    if (error) *error = "update carries no parameter kind";
    return false;
  }
  update.set_avatar(0);
  update.set_sequence(++last_sequence_);
  if (update.start_ms() == 0) {
    const double now = clock_.synchronized() ? server_time_ms() : 0.0;
    update.set_start_ms(static_cast<std::uint64_t>(std::max(1.0, now)) + options_.start_lead_ms);
  }
  AvatarReplica& self = room_[avatar_];
  self.avatar = avatar_;
  if (placement == SendPlacement::kContinue && synthesizer_ && self.has_update) {
    // A current motion that cannot be prepared has no pose to continue from: sent as given.
    if (const PreparedMotion* current = prepared(self, false, nullptr)) {
      std::optional<double> heading;
      if (update.has_anchor()) heading = static_cast<double>(update.anchor().heading_cdeg()) / 100.0;
      pb::Anchor anchor;
      if (!synthesizer_->continuation_anchor(*current, static_cast<double>(update.start_ms()), update, heading, &anchor,
                                             error))
        return false;
      // Anchors are sticky: the same placement as now goes as no bytes at all.
      if (anchor.SerializeAsString() == wire::carried_anchor(self.update).SerializeAsString())
        update.clear_anchor();
      else
        *update.mutable_anchor() = anchor;
    }
  }
  pb::Envelope envelope;
  *envelope.mutable_update() = update;
  send(envelope);
  ++stats_.updates_sent;
  update.set_avatar(avatar_);
  pending_own_.push_back(update);
  update.clear_sequence();  // replicas hold what the room holds
  replace_update(self, &update);
  own_update_ = self.update;  // resolved (sticky anchor carried), what a resumed session continues from
  return true;
}

bool Client::send_checksum(std::uint32_t avatar, std::uint64_t time_ms, std::string* error) {
  if (state_ != ClientState::kJoined || !database_) {
    if (error) *error = "not joined";
    return false;
  }
  motion::Pose pose(database_->skeleton().segment_count());
  if (motion::JobStatus s = synthesize(avatar, static_cast<double>(time_ms), pose.view()); !s) {
    if (error) *error = s.error;
    return false;
  }
  pb::Envelope envelope;
  envelope.mutable_pose_checksum()->set_avatar(avatar);
  envelope.mutable_pose_checksum()->set_time_ms(time_ms);
  envelope.mutable_pose_checksum()->set_digest(wire::pose_digest(pose.view().floats()));
  send(envelope);
  return true;
}

double Client::server_time_ms() const { return clock_.server_time_us(local_us()) / 1000.0; }

motion::JobStatus Client::synthesize(std::uint32_t avatar, double time_ms, motion::PoseView out,
                                     std::string* detail) const {
  if (!synthesizer_) return motion::JobStatus::Fail("client: no database yet");
  const auto it = room_.find(avatar);
  if (it == room_.end()) return motion::JobStatus::Fail("client: no such avatar in the room");
  const AvatarReplica& replica = it->second;
  if (!replica.has_update) return motion::JobStatus::Fail("client: the avatar has sent no parameters yet");
  const bool previous = replica.has_previous && time_ms < static_cast<double>(replica.update.start_ms());
  const PreparedMotion* motion = prepared(replica, previous, detail);
  if (!motion) return motion::JobStatus::Fail("client: the avatar's update cannot be synthesized (see the detail)");
  return synthesizer_->evaluate(*motion, time_ms, out);
}

void Client::replace_update(AvatarReplica& replica, pb::ParameterUpdate* update) {
  if (replica.has_update) {
    wire::carry_anchor(replica.update, update);
    replica.previous.Swap(&replica.update);
    replica.prepared_previous = std::move(replica.prepared);  // leaves prepared null
    replica.has_previous = true;
  }
  replica.update.Swap(update);
  replica.has_update = true;
}

void Client::reconcile_own(pb::ParameterUpdate* echo) {
  const std::uint32_t sequence = echo->sequence();
  // Updates before it that came back with an Error were withdrawn already;
  // any left without one were not relayed either.
  bool withdrawn = false;
  while (!pending_own_.empty() && pending_own_.front().sequence() < sequence) {
    pending_own_.pop_front();
    withdrawn = true;
  }
  if (pending_own_.empty() || pending_own_.front().sequence() != sequence) {
    if (withdrawn) rebuild_own();
    return;  // not one of this session's (it cannot happen with a conforming server)
  }
  pb::ParameterUpdate sent = std::move(pending_own_.front());
  pending_own_.pop_front();
  sent.clear_sequence();
  echo->clear_sequence();
  const bool corrected = sent.SerializeAsString() != echo->SerializeAsString();
  replace_update(confirmed_own_, echo);
  if (corrected) ++stats_.own_updates_corrected;
  if (corrected || withdrawn) rebuild_own();
}

void Client::reject_own(std::uint32_t sequence) {
  const auto it = std::find_if(pending_own_.begin(), pending_own_.end(),
                               [&](const pb::ParameterUpdate& u) { return u.sequence() == sequence; });
  if (it == pending_own_.end()) return;
  pending_own_.erase(it);
  ++stats_.own_updates_rejected;
  rebuild_own();
}

void Client::rebuild_own() {
  AvatarReplica& self = room_[avatar_];
  self.avatar = avatar_;
  self.has_update = confirmed_own_.has_update;
  self.update = confirmed_own_.update;
  self.has_previous = confirmed_own_.has_previous;
  self.previous = confirmed_own_.previous;
  self.prepared.reset();
  self.prepared_previous.reset();
  for (const pb::ParameterUpdate& sent : pending_own_) {
    pb::ParameterUpdate copy = sent;
    copy.clear_sequence();
    replace_update(self, &copy);
  }
  if (self.has_update)
    own_update_ = self.update;
  else
    own_update_.reset();
}

const PreparedMotion* Client::prepared(const AvatarReplica& replica, bool previous, std::string* error) const {
  std::unique_ptr<AvatarReplica::Prepared>& p = previous ? replica.prepared_previous : replica.prepared;
  if (!p) {
    p = std::make_unique<AvatarReplica::Prepared>();
    if (!synthesizer_->prepare(previous ? replica.previous : replica.update, &p->motion, &p->error) && p->error.empty())
      p->error = "cannot be prepared";
  }
  if (!p->error.empty()) {
    if (error) *error = p->error;
    return nullptr;
  }
  return &p->motion;
}

void Client::ping() {
  pb::Envelope ping;
  ping.mutable_ping()->set_client_time_us(static_cast<std::uint64_t>(local_us()));
  send(ping);
  ++pings_sent_;
  schedule_ping(pings_sent_ < options_.initial_pings ? options_.initial_ping_spacing : options_.ping_interval);
}

void Client::schedule_ping(Milliseconds after) {
  ping_timer_.expires_after(after);
  ping_timer_.async_wait([this, g = std::weak_ptr<char>(alive_), gen = generation_](error_code ec) {
    if (ec || g.expired() || gen != generation_) return;
    ping();
  });
}

}  // namespace interpose::client
