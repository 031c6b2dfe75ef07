// interpose-client: a headless simulation client. Drives its avatar from a
// scenario, synthesizes every avatar of the room at --fps, exchanges pose
// checksums with the others, optionally records the whole room to BVH (one
// file per avatar, --record DIR), and prints a summary. Logic: the library.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>

#include <boost/asio/io_context.hpp>
#include <boost/program_options.hpp>
#include <spdlog/spdlog.h>

#include "interpose/bvh/export.h"
#include "interpose/client/client.h"
#include "interpose/client/scenario.h"

namespace po = boost::program_options;
using namespace interpose;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  client::ClientOptions o;
  std::string scenario_name = "mixed", cache_dir, log_level = "warn", record_dir;
  double duration_s = 10, change_s = 2, fps = 30, checksum_s = 1;
  std::uint32_t seed = 1;
  po::options_description options("interpose-client options");
  options.add_options()("help,h", "show this help")
      ("host", po::value(&o.host)->default_value(o.host), "server address")
      ("port", po::value(&o.port)->default_value(o.port), "server port")
      ("room", po::value(&o.room)->default_value(o.room), "room")
      ("name", po::value(&o.name)->default_value("interpose-client"), "client name (server logs)")
      ("auth-token", po::value(&o.auth_token), "auth token")
      ("cache-dir", po::value(&cache_dir), "database cache (default: $XDG_CACHE_HOME/interpose)")
      ("scenario", po::value(&scenario_name)->default_value(scenario_name), client::Scenario::Names())
      ("seed", po::value(&seed)->default_value(seed), "scenario seed")
      ("change-s", po::value(&change_s)->default_value(change_s), "seconds between parameter changes")
      ("fps", po::value(&fps)->default_value(fps), "synthesis rate for every avatar")
      ("checksum-s", po::value(&checksum_s)->default_value(checksum_s), "seconds between pose checksums (0: none)")
      ("duration-s", po::value(&duration_s)->default_value(duration_s), "run time")
      ("record", po::value(&record_dir), "record every avatar's synthesized motion at --fps to DIR/avatar_<id>.bvh")
      ("log-level", po::value(&log_level)->default_value(log_level), "spdlog level");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, options), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "interpose-client: " << e.what() << "\n" << options;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << options;
    return 0;
  }
  if (!client::Scenario::Valid(scenario_name) || !(fps > 0) || !(change_s > 0) || !(duration_s > 0)) {
    std::cerr << "interpose-client: bad --scenario, --fps, --change-s or --duration-s\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  o.cache_dir = cache_dir;
  boost::asio::io_context io(1);
  client::Client c(io.get_executor(), o);
  client::Scenario scenario(scenario_name, seed);
  std::mt19937 rng(seed);
  c.start();

  auto seconds = [](double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  const Clock::time_point start = Clock::now(), end = start + seconds(duration_s);
  const Clock::duration frame = seconds(1.0 / fps);
  Clock::time_point next_frame = start, next_change = start, next_checksum = start + seconds(checksum_s);
  std::uint64_t poses = 0, unsupported = 0, frames = 0;
  double first_pose_ms = -1;
  std::string last_failure;
  motion::Pose pose;
  // Recording: every avatar's poses from its first synthesized frame on; a
  // frame it cannot be synthesized in repeats its last pose, so the take
  // stays at --fps.
  std::map<std::uint32_t, std::vector<motion::Pose>> recording;
  while (Clock::now() < end) {
    io.restart();
    io.run_until(std::min(next_frame, end));
    const auto now = Clock::now();
    if (!c.joined() || !c.database()) {
      next_frame = now + frame;
      continue;
    }
    if (now >= next_change) {
      std::string error;
      if (!c.send_update(scenario.next(*c.database()), &error)) spdlog::warn("event=send_failed error=\"{}\"", error);
      next_change = now + seconds(change_s);
    }
    if (now >= next_frame) {
      ++frames;
      if (pose.segment_count() != c.database()->skeleton().segment_count())
        pose = motion::Pose(c.database()->skeleton().segment_count());
      const double t = c.server_time_ms();
      for (const auto& [id, avatar] : c.room()) {
        if (!avatar.has_update) continue;
        std::string detail;
        const motion::JobStatus s = c.synthesize(id, t, pose.view(), &detail);
        if (s) {
          ++poses;
          if (first_pose_ms < 0) first_pose_ms = std::chrono::duration<double, std::milli>(now - start).count();
        } else {
          ++unsupported;
          last_failure = detail.empty() ? s.error : detail;
        }
        if (!record_dir.empty()) {
          std::vector<motion::Pose>& take = recording[id];
          if (s) take.push_back(pose);
          else if (!take.empty()) take.push_back(take.back());
        }
      }
      next_frame += frame;
      if (next_frame < now) next_frame = now + frame;
    }
    if (checksum_s > 0 && now >= next_checksum && c.room().size() > 1) {
      // A checksum of a random avatar we can synthesize, at the current time.
      std::vector<std::uint32_t> ids;
      for (const auto& [id, avatar] : c.room())
        if (avatar.has_update) ids.push_back(id);
      if (!ids.empty()) {
        std::string error;
        const std::uint32_t id = ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng)];
        c.send_checksum(id, static_cast<std::uint64_t>(c.server_time_ms()), &error);
      }
      next_checksum = now + seconds(checksum_s);
    }
  }
  std::size_t recorded = 0;
  if (!record_dir.empty() && c.database()) {
    std::error_code ec;
    std::filesystem::create_directories(record_dir, ec);
    for (const auto& [id, take] : recording) {
      if (take.empty()) continue;
      const std::filesystem::path file = std::filesystem::path(record_dir) / ("avatar_" + std::to_string(id) + ".bvh");
      std::string error;
      if (bvh::save_bvh(file, c.database()->skeleton(), take, 1.0 / fps, {}, &error)) {
        ++recorded;
      } else {
        std::cerr << "interpose-client: recording " << file << ": " << error << "\n";
      }
    }
  }
  const auto& s = c.stats();
  std::cout << "client " << o.name << " avatar " << c.avatar() << " state " << client::to_string(c.state()) << "\n"
            << "database bytes received " << s.database_bytes_received << " (from cache: " << s.databases_from_cache
            << ", corrupted chunks " << s.chunks_corrupted << ")\n"
            << "updates sent " << s.updates_sent << ", received " << s.updates_received << "; room "
            << c.room().size() << " avatars\n"
            << "frames " << frames << ", poses synthesized " << poses << ", failed " << unsupported
            << (last_failure.empty() ? std::string() : " (last: " + last_failure + ")") << ", first pose after "
            << first_pose_ms << " ms\n"
            << "pose checksums: matched " << s.checksums_matched << ", mismatched " << s.checksums_mismatched
            << ", unverifiable " << s.checksums_unverifiable << "\n"
            << "clock offset " << c.clock().offset_us() / 1000.0 << " ms, round trip " << c.clock().round_trip_us()
            << " us; errors " << s.errors_received << ", warnings " << s.warnings_received << "\n";
  if (!record_dir.empty()) std::cout << "recorded " << recorded << " avatars to " << record_dir << "\n";
  c.stop();
  return c.stats().checksums_mismatched == 0 && s.errors_received == 0 && unsupported == 0 ? 0 : 1;
}
