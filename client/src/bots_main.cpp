// interpose-bots: N bot connections in one process against a running
// interpose-server; prints (or --json) the load report. Logic: load_generator.
#include <iostream>

#include <boost/program_options.hpp>
#include <spdlog/spdlog.h>

#include "interpose/client/load_generator.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  interpose::client::LoadOptions o;
  long warmup_ms = o.warmup.count(), duration_ms = o.duration.count(), drain_ms = o.drain.count(), poll_ms = 0;
  std::string cache_dir, log_level = "warn";
  po::options_description options("interpose-bots options");
  options.add_options()("help,h", "show this help")
      ("host", po::value(&o.host)->default_value(o.host), "server address")
      ("port", po::value(&o.port)->default_value(o.port), "server port")
      ("room", po::value(&o.room)->default_value(o.room), "room every bot joins")
      ("bots,n", po::value(&o.bots)->default_value(o.bots), "bot connections")
      ("rate", po::value(&o.rate_hz)->default_value(o.rate_hz), "parameter changes per bot per second")
      ("threads", po::value(&o.threads)->default_value(o.threads), "io threads for the bots")
      ("keep-replicas", po::bool_switch(&o.keep_replicas), "every bot keeps a replica of every avatar, like a full client")
      ("kind", po::value(&o.kind)->default_value(o.kind), "reach (ReachPose in the 'reach' grid) | walk (Generic over the 'walk' grid)")
      ("warmup-ms", po::value(&warmup_ms)->default_value(warmup_ms), "sending before the window")
      ("duration-ms", po::value(&duration_ms)->default_value(duration_ms), "measurement window")
      ("drain-ms", po::value(&drain_ms)->default_value(drain_ms), "wait for in-flight updates")
      ("poll-ms", po::value(&poll_ms)->default_value(poll_ms), "0: react to each socket event; >0: poll every N ms (batched reads)")
      ("cache-dir", po::value(&cache_dir), "database cache (default: a fresh temp dir, cold start)")
      ("json", "print the report as JSON")
      ("log-level", po::value(&log_level)->default_value(log_level), "spdlog level");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, options), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "interpose-bots: " << e.what() << "\n" << options;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << options;
    return 0;
  }
  if (!(o.rate_hz > 0) || o.bots == 0) {
    std::cerr << "interpose-bots: --rate must be > 0 and --bots >= 1\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  o.warmup = std::chrono::milliseconds(warmup_ms);
  o.duration = std::chrono::milliseconds(duration_ms);
  o.drain = std::chrono::milliseconds(drain_ms);
  o.cache_dir = cache_dir;
  o.poll_interval = std::chrono::milliseconds(poll_ms);
  const auto report = interpose::client::run_load(o);
  std::cout << (vm.count("json") ? report.to_json() : report.to_text());
  return report.errors == 0 && report.lost == 0 && report.joined == report.bots ? 0 : 1;
}
