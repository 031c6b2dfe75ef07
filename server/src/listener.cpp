#include "listener.h"

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>
#include <spdlog/spdlog.h>

#include "interpose/wire/framing.h"
#include "session.h"

namespace interpose::server {

namespace asio = boost::asio;
using boost::system::error_code;

Listener::Listener(asio::io_context& io, std::shared_ptr<SharedState> state)
    : io_(io), acceptor_(asio::make_strand(io)), state_(std::move(state)) {}

bool Listener::open(const asio::ip::tcp::endpoint& endpoint, std::string* error) {
  error_code ec;
  auto fail = [&](const char* what) {
    if (error) *error = std::string(what) + " " + endpoint.address().to_string() + ":" +
                        std::to_string(endpoint.port()) + ": " + ec.message();
    return false;
  };
  acceptor_.open(endpoint.protocol(), ec);
  if (ec) return fail("open");
  acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (ec) return fail("set_option reuse_address");
  acceptor_.bind(endpoint, ec);
  if (ec) return fail("bind");
  acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return fail("listen");
  return true;
}

std::uint16_t Listener::port() const {
  error_code ec;
  return acceptor_.local_endpoint(ec).port();
}

void Listener::run() { do_accept(); }

void Listener::stop() {
  asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
    error_code ec;
    self->acceptor_.close(ec);
  });
}

void Listener::do_accept() {
  // Each session gets its own strand.
  acceptor_.async_accept(asio::make_strand(io_), [self = shared_from_this()](error_code ec, asio::ip::tcp::socket s) {
    self->on_accept(ec, std::move(s));
  });
}

void Listener::on_accept(error_code ec, asio::ip::tcp::socket socket) {
  if (ec) {
    if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
    spdlog::warn("event=accept_error error=\"{}\"", ec.message());
  } else {
    state_->counters().accepted.fetch_add(1, std::memory_order_relaxed);
    auto session = std::make_shared<Session>(std::move(socket), state_);
    if (state_->add_session(session)) {
      session->start();
    } else {
      state_->counters().rejected_full.fetch_add(1, std::memory_order_relaxed);
      session->shutdown(pb::ERROR_SERVER_FULL, "server full: " + std::to_string(state_->config().max_clients) +
                                                   " clients connected");
    }
  }
  if (acceptor_.is_open()) do_accept();
}

}  // namespace interpose::server
