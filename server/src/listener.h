#pragma once
// Accepts connections and starts a Session for each (private to the server
// library). Connections beyond max_clients get ERROR_SERVER_FULL and are closed.

#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include "shared_state.h"

namespace interpose::server {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(boost::asio::io_context& io, std::shared_ptr<SharedState> state);
  bool open(const boost::asio::ip::tcp::endpoint& endpoint, std::string* error);
  std::uint16_t port() const;
  void run();
  void stop();

 private:
  void do_accept();
  void on_accept(boost::system::error_code ec, boost::asio::ip::tcp::socket socket);
  void refuse(boost::asio::ip::tcp::socket socket);

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::shared_ptr<SharedState> state_;
};

}  // namespace interpose::server
