// interpose-server: loads or builds the motion database, then serves it and
// relays parameter messages until SIGINT/SIGTERM. All logic is in the library.
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/program_options.hpp>
#include <spdlog/spdlog.h>

#include "interpose/catalog/default_database.h"
#include "interpose/server/server.h"

namespace po = boost::program_options;
using namespace interpose;

int main(int argc, char** argv) {
  server::ServerConfig config;
  std::string database_file, export_file, log_level = "info";
  long handshake_ms = config.handshake_timeout.count(), idle_ms = config.idle_timeout.count(),
       heartbeat_ms = config.heartbeat_interval.count(), stats_ms = config.stats_interval.count(),
       coalesce_us = config.write_coalesce.count(), join_announce_ms = config.join_announce_delay.count();
  po::options_description options("interpose-server options");
  options.add_options()("help,h", "show this help")
      ("address", po::value(&config.address)->default_value(config.address), "listen address")
      ("port", po::value(&config.port)->default_value(7450), "listen port (0: ephemeral)")
      ("threads", po::value(&config.threads)->default_value(config.threads), "io threads")
      ("database", po::value(&database_file), "serialized database file (default: the embedded default database)")
      ("export-database", po::value(&export_file), "write the database that would be served to FILE and exit")
      ("max-clients", po::value(&config.max_clients)->default_value(config.max_clients), "connection limit")
      ("max-frame-bytes", po::value(&config.max_frame_bytes)->default_value(config.max_frame_bytes), "largest incoming frame")
      ("handshake-timeout-ms", po::value(&handshake_ms)->default_value(handshake_ms), "connect -> Hello")
      ("idle-timeout-ms", po::value(&idle_ms)->default_value(idle_ms), "close after this long without a message")
      ("heartbeat-ms", po::value(&heartbeat_ms)->default_value(heartbeat_ms), "server ping interval when idle")
      ("rate-limit", po::value(&config.rate_limit_per_s)->default_value(config.rate_limit_per_s), "messages/s per client")
      ("rate-burst", po::value(&config.rate_burst)->default_value(config.rate_burst), "token bucket capacity")
      ("max-send-queue-bytes", po::value(&config.max_send_queue_bytes)->default_value(config.max_send_queue_bytes),
       "slow-consumer limit per client")
      ("write-coalesce-us", po::value(&coalesce_us)->default_value(coalesce_us),
       "a busy client's next write waits until this long after its last one (batches frames; 0: off)")
      ("join-announce-ms", po::value(&join_announce_ms)->default_value(join_announce_ms),
       "joins are announced to the room in batches at most this long after the first (0: next event-loop turn)")
      ("chunk-bytes", po::value(&config.database_chunk_bytes)->default_value(config.database_chunk_bytes),
       "database download chunk size")
      ("auth-token", po::value(&config.auth_token), "require this token in Hello")
      ("stats-ms", po::value(&stats_ms)->default_value(stats_ms), "stats log interval (0: off)")
      ("log-level", po::value(&log_level)->default_value(log_level), "trace|debug|info|warn|error|off");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, options), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "interpose-server: " << e.what() << "\n" << options;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << options;
    return 0;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  config.handshake_timeout = server::Milliseconds(handshake_ms);
  config.idle_timeout = server::Milliseconds(idle_ms);
  config.heartbeat_interval = server::Milliseconds(heartbeat_ms);
  config.stats_interval = server::Milliseconds(stats_ms);
  config.write_coalesce = std::chrono::microseconds(coalesce_us);
  config.join_announce_delay = server::Milliseconds(join_announce_ms);

  std::string error;
  std::shared_ptr<const server::DistributedDatabase> database;
  if (database_file.empty()) {
    catalog::DefaultDatabaseReport built;
    auto embedded = catalog::build_default_database(&built, &error);
    if (embedded) {
      spdlog::info("event=database_built name=default seconds={:.3f}", built.build_seconds);
      database = server::DistributedDatabase::Create(std::move(*embedded),
                                                     {"default", "embedded default database (common/catalog)", "interpose-server"},
                                                     config.database_chunk_bytes, &error);
    }
  } else {
    std::ifstream in(database_file, std::ios::binary);
    if (!in) {
      spdlog::error("event=database_error file={} error=\"cannot open\"", database_file);
      return 1;
    }
    std::ostringstream bytes;
    bytes << in.rdbuf();
    database = server::DistributedDatabase::FromBytes(bytes.str(), config.database_chunk_bytes, &error);
  }
  if (!database) {
    spdlog::error("event=database_error error=\"{}\"", error);
    return 1;
  }

  if (!export_file.empty()) {
    std::ofstream out(export_file, std::ios::binary | std::ios::trunc);
    out.write(database->bytes().data(), static_cast<std::streamsize>(database->bytes().size()));
    if (!out) {
      spdlog::error("event=export_error file={}", export_file);
      return 1;
    }
    spdlog::info("event=exported file={} bytes={}", export_file, database->bytes().size());
    return 0;
  }

  boost::asio::io_context io(static_cast<int>(config.threads));
  server::Server srv(io, config, database);
  if (!srv.start(&error)) {
    spdlog::error("event=listen_error error=\"{}\"", error);
    return 1;
  }
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](boost::system::error_code ec, int signal) {
    if (ec) return;
    spdlog::info("event=shutdown signal={}", signal);
    srv.stop();
  });
  std::vector<std::thread> threads;
  for (unsigned i = 1; i < config.threads; ++i) threads.emplace_back([&] { io.run(); });
  io.run();
  for (auto& t : threads) t.join();
  spdlog::info("event=stopped");
  return 0;
}
