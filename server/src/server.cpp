#include "interpose/server/server.h"

#include <boost/asio/ip/address.hpp>
#include <spdlog/spdlog.h>

#include "interpose/wire/digest.h"
#include "listener.h"
#include "session.h"
#include "shared_state.h"

namespace interpose::server {

Server::Server(boost::asio::io_context& io, ServerConfig config, std::shared_ptr<const DistributedDatabase> database)
    : io_(io), stats_timer_(io), state_(std::make_shared<SharedState>(io.get_executor(), std::move(config), std::move(database))) {}

Server::~Server() { stop(); }

bool Server::start(std::string* error) {
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(state_->config().address, ec);
  if (ec) {
    if (error) *error = "invalid listen address '" + state_->config().address + "': " + ec.message();
    return false;
  }
  listener_ = std::make_shared<Listener>(io_, state_);
  if (!listener_->open({address, state_->config().port}, error)) return false;
  port_ = listener_->port();
  listener_->run();
  running_ = true;
  arm_stats();
  const DistributedDatabase& db = state_->database();
  spdlog::info("event=listening address={} port={} database_id={} database_bytes={} chunks={}",
               state_->config().address, port_, wire::to_hex(db.id()).substr(0, 16), db.bytes().size(),
               db.chunk_count());
  return true;
}

void Server::stop() {
  if (!running_.exchange(false)) return;
  listener_->stop();
  stats_timer_.cancel();
  for (const auto& session : state_->sessions()) session->shutdown(pb::ERROR_SHUTTING_DOWN, "server shutting down");
}

std::uint64_t Server::now_ms() const { return state_->now_ms(); }

void Server::arm_stats() {
  if (state_->config().stats_interval.count() <= 0) return;
  stats_timer_.expires_after(state_->config().stats_interval);
  stats_timer_.async_wait([this](boost::system::error_code ec) {
    if (ec || !running_) return;
    const ServerStats s = stats();
    spdlog::info(
        "event=stats clients={} accepted={} messages_in={} messages_out={} bytes_in={} bytes_out={} "
        "database_bytes_served={} updates_relayed={} protocol_errors={} slow_consumers={} rejected_full={}",
        s.clients, s.accepted, s.messages_in, s.messages_out, s.bytes_in, s.bytes_out, s.database_bytes_served,
        s.updates_relayed, s.protocol_errors, s.slow_consumers, s.rejected_full);
    arm_stats();
  });
}

ServerStats Server::stats() const {
  const Counters& c = state_->counters();
  ServerStats s;
  s.clients = c.clients.load();
  s.accepted = c.accepted.load();
  s.rejected_full = c.rejected_full.load();
  s.messages_in = c.messages_in.load();
  s.messages_out = c.messages_out.load();
  s.bytes_in = c.bytes_in.load();
  s.bytes_out = c.bytes_out.load();
  s.database_bytes_served = c.database_bytes_served.load();
  s.updates_relayed = c.updates_relayed.load();
  s.protocol_errors = c.protocol_errors.load();
  s.slow_consumers = c.slow_consumers.load();
  return s;
}

}  // namespace interpose::server
