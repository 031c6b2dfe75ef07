#pragma once
// Client-side helpers on top of the server test support: a temp cache dir and
// bounded event-loop runs.

#include <chrono>
#include <filesystem>
#include <functional>
#include <random>

#include <boost/asio/io_context.hpp>

#include "../server/net_test_support.h"
#include "interpose/client/client.h"

namespace interpose::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("interpose-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Runs io until pred() holds or `wait` passes (an upper bound against hangs).
inline bool run_until(boost::asio::io_context& io, const std::function<bool()>& pred,
                      std::chrono::milliseconds wait = kWait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    io.restart();
    io.run_for(std::chrono::milliseconds(2));
  }
  return true;
}

inline client::ClientOptions client_options(std::uint16_t port, const std::filesystem::path& cache,
                                            const std::string& name = "test") {
  client::ClientOptions options;
  options.port = port;
  options.cache_dir = cache;
  options.name = name;
  options.reconnect = false;
  return options;
}

}  // namespace interpose::testing
