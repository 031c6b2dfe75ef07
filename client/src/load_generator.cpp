#include "interpose/client/load_generator.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <memory>
#include <random>
#include <sstream>
#include <thread>

#include <boost/asio/steady_timer.hpp>
#include <spdlog/spdlog.h>

#include "interpose/client/client.h"
#include "interpose/wire/quantize.h"

namespace interpose::client {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

std::size_t frame_size(const pb::ParameterUpdate& update) {
  using google::protobuf::io::CodedOutputStream;
  const std::size_t body = update.ByteSizeLong();
  const std::size_t envelope = 1 + CodedOutputStream::VarintSize64(body) + body;
  return CodedOutputStream::VarintSize64(envelope) + envelope;
}

struct Bot {
  std::unique_ptr<Client> client;
  std::unique_ptr<boost::asio::steady_timer> timer;
  std::vector<Clock::time_point> send_times;  // ring of in-flight send times
  std::uint64_t sent = 0;
  Clock::time_point started{};
  double first_pose_ms = -1;
  std::mt19937 rng;
};

double percentile(std::vector<float>& sorted, double p) {
  if (sorted.empty()) return 0;
  const std::size_t i = std::min(sorted.size() - 1, static_cast<std::size_t>(p * static_cast<double>(sorted.size())));
  return sorted[i];
}

}  // namespace

LoadReport run_load(const LoadOptions& options) {
  LoadReport report;
  report.bots = options.bots;
  boost::asio::io_context io(1);
  std::filesystem::path cache = options.cache_dir;
  bool remove_cache = false;
  if (cache.empty()) {
    std::random_device rd;
    cache = std::filesystem::temp_directory_path() / ("interpose-bots-" + std::to_string(rd()));
    remove_cache = true;
  }
  const std::uint32_t n = std::max<std::uint32_t>(1, options.bots);
  std::vector<Bot> bots(n);
  std::vector<std::uint32_t> bot_of_avatar;  // by avatar id (server ids are small and dense); n = none
  // [sender * n + receiver]: one update reaches every receiver at about the
  // same time, so its counters are adjacent in memory.
  std::vector<std::uint32_t> received(static_cast<std::size_t>(n) * n, 0);
  // Ring of send times per bot: ~10 s of updates in flight (power of two).
  std::size_t ring = 16;
  while (static_cast<double>(ring) < options.rate_hz * 10.0 + 16.0) ring *= 2;
  const std::size_t ring_mask = ring - 1;
  std::vector<float> latencies_ms;
  const double expected_guess = options.rate_hz * static_cast<double>(n) * static_cast<double>(n - 1) *
                                std::chrono::duration<double>(options.duration).count();
  latencies_ms.reserve(static_cast<std::size_t>(std::min(expected_guess * 1.1, 5e7)));
  Clock::time_point window_start = Clock::time_point::max(), window_end = Clock::time_point::max();
  std::uint64_t window_sent = 0, deliveries = 0, anomalies = 0, synthesis_failures = 0;
  double frame_bytes_sum = 0;

  auto make_update = [&](Bot& bot) {
    pb::ParameterUpdate update;
    std::string error;
    if (options.kind == "wave") {
      const float a[1] = {std::uniform_real_distribution<float>(10.0f, 60.0f)(bot.rng)};
      *update.mutable_generic() = *wire::make_generic(1, a, &error);
    } else {
      std::uniform_real_distribution<float> x(-0.6f, 0.0f), y(0.8f, 1.6f), z(0.1f, 0.6f);
      *update.mutable_reach_pose() = *wire::make_reach_pose({x(bot.rng), y(bot.rng), z(bot.rng)}, &error);
    }
    return update;
  };

  auto start_bot = [&](std::uint32_t i) {
    Bot& bot = bots[i];
    bot.rng.seed(1234 + i);
    bot.send_times.resize(ring);
    ClientOptions co;
    co.host = options.host;
    co.port = options.port;
    co.room = options.room;
    co.name = "bot" + std::to_string(i);
    co.cache_dir = cache;
    co.reconnect = false;
    co.ping_interval = std::chrono::milliseconds(2000);
    bot.client = std::make_unique<Client>(io.get_executor(), co);
    bot.timer = std::make_unique<boost::asio::steady_timer>(io);
    bot.client->on_update = [&, i](const pb::ParameterUpdate& update) {
      const auto now = Clock::now();
      if (update.avatar() >= bot_of_avatar.size() || bot_of_avatar[update.avatar()] == n) return;
      const std::uint32_t s = bot_of_avatar[update.avatar()];
      const std::uint32_t k = received[static_cast<std::size_t>(s) * n + i]++;
      if (k >= bots[s].sent) {
        ++anomalies;
        return;
      }
      if (bots[s].sent - k > ring) {  // older than the ring: cannot be timed
        ++anomalies;
        return;
      }
      const Clock::time_point sent_at = bots[s].send_times[k & ring_mask];
      if (sent_at >= window_start && sent_at < window_end) {
        ++deliveries;
        latencies_ms.push_back(static_cast<float>(ms_since(sent_at, now)));
        frame_bytes_sum += static_cast<double>(frame_size(update));
      }
    };
    bot.started = Clock::now();
    bot.client->start();
  };

  // Poll until each joined bot has rendered its first pose (own avatar from
  // a local update: what a new client shows at once).
  auto poll_first_poses = [&] {
    std::uint32_t done = 0;
    for (Bot& bot : bots) {
      if (!bot.client) continue;
      if (bot.first_pose_ms < 0 && bot.client->joined() && bot.client->synthesizer()) {
        const motion::Database& db = *bot.client->database();
        motion::Pose pose(db.skeleton().segment_count());
        pb::ParameterUpdate update = make_update(bot);
        update.set_start_ms(1);
        if (bot.client->synthesizer()->synthesize(update, 1.0, pose.view()))
          bot.first_pose_ms = ms_since(bot.started, Clock::now());
        else
          ++synthesis_failures;
      }
      if (bot.first_pose_ms >= 0) ++done;
    }
    return done;
  };
  auto run_until = [&](auto pred, Clock::time_point deadline) {
    while (!pred() && Clock::now() < deadline) {
      io.restart();
      if (options.poll_interval.count() > 0) {
        // Bounded: poll() alone keeps running while traffic keeps arriving.
        for (int k = 0; k < 100000 && io.poll_one() > 0; ++k) {
        }
        std::this_thread::sleep_for(options.poll_interval);
      } else {
        io.run_for(std::chrono::milliseconds(1));
      }
    }
    return pred();
  };

  const auto connect_deadline = Clock::now() + options.connect_timeout;
  start_bot(0);
  run_until([&] { return poll_first_poses() == 1 || bots[0].client->state() == ClientState::kStopped; },
            connect_deadline);
  report.cold_first_pose_ms = bots[0].first_pose_ms;
  report.database_bytes = bots[0].client->stats().database_bytes_received;
  if (bots[0].client->joined())
    report.database_download_ms = ms_since(bots[0].client->stats().connect_started, bots[0].client->stats().database_ready);
  for (std::uint32_t i = 1; i < n; ++i) start_bot(i);
  run_until([&] { return poll_first_poses() == n; }, connect_deadline);

  for (std::uint32_t i = 0; i < n; ++i)
    if (bots[i].client->joined()) {
      ++report.joined;
      const std::uint32_t avatar = bots[i].client->avatar();
      if (avatar >= bot_of_avatar.size()) bot_of_avatar.resize(avatar + 1, n);
      bot_of_avatar[avatar] = i;
    }
  if (report.joined > 0) {
    const motion::Database& db = *bots[0].client->database();
    report.skeleton_segments = static_cast<std::uint32_t>(db.skeleton().segment_count());
  }
  std::vector<double> warm;
  for (std::uint32_t i = 1; i < n; ++i) {
    if (bots[i].first_pose_ms >= 0) warm.push_back(bots[i].first_pose_ms);
    report.database_bytes_other_bots += bots[i].client->stats().database_bytes_received;
  }
  std::sort(warm.begin(), warm.end());
  if (!warm.empty()) {
    report.warm_first_pose_ms_max = warm.back();
    report.warm_first_pose_ms_median = warm[warm.size() / 2];
  }
  // Let every Joined/AvatarJoined settle before anyone sends.
  run_until([] { return false; }, Clock::now() + std::chrono::milliseconds(200));

  // Senders: one timer per bot at rate_hz, random phase.
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options.rate_hz));
  bool sending = true;
  std::function<void(std::uint32_t)> arm = [&](std::uint32_t i) {
    Bot& bot = bots[i];
    bot.timer->expires_at(bot.timer->expiry() + period);
    bot.timer->async_wait([&, i](boost::system::error_code ec) {
      if (ec || !sending) return;
      Bot& b = bots[i];
      if (b.client->joined()) {
        std::string error;
        const auto now = Clock::now();
        b.send_times[b.sent & ring_mask] = now;
        if (b.client->send_update(make_update(b), &error)) {
          ++b.sent;
          if (now >= window_start && now < window_end) ++window_sent;
        }
      }
      arm(i);
    });
  };
  const auto t0 = Clock::now();
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!bots[i].client->joined()) continue;
    bots[i].timer->expires_at(t0 + std::chrono::duration_cast<Clock::duration>(
                                       period * std::uniform_real_distribution<double>(0, 1)(bots[i].rng)));
    arm(i);
  }
  run_until([] { return false; }, t0 + options.warmup);
  window_start = Clock::now();
  window_end = window_start + options.duration;
  run_until([] { return false; }, window_end);
  sending = false;
  for (Bot& bot : bots) bot.timer->cancel();
  run_until([] { return false; }, Clock::now() + options.drain);

  report.seconds = std::chrono::duration<double>(options.duration).count();
  report.updates_sent = window_sent;
  report.deliveries = deliveries;
  report.expected = window_sent * (report.joined > 0 ? report.joined - 1 : 0);
  report.lost = report.expected > deliveries ? report.expected - deliveries : 0;
  report.deliveries_per_s = static_cast<double>(deliveries) / report.seconds;
  std::sort(latencies_ms.begin(), latencies_ms.end());
  report.latency_p50_ms = percentile(latencies_ms, 0.50);
  report.latency_p90_ms = percentile(latencies_ms, 0.90);
  report.latency_p99_ms = percentile(latencies_ms, 0.99);
  report.latency_max_ms = latencies_ms.empty() ? 0 : latencies_ms.back();
  report.update_frame_bytes = deliveries ? frame_bytes_sum / static_cast<double>(deliveries) : 0;
  const double per_bot_rate = report.joined ? static_cast<double>(window_sent) / report.joined / report.seconds : 0;
  report.bytes_per_avatar_per_s = report.update_frame_bytes * per_bot_rate;
  report.pose_stream_bytes_per_avatar_per_s =
      options.pose_stream_hz * (static_cast<double>(report.skeleton_segments) * 4 * 2 + 3 * 4);
  report.pose_stream_ratio =
      report.bytes_per_avatar_per_s > 0 ? report.pose_stream_bytes_per_avatar_per_s / report.bytes_per_avatar_per_s : 0;

  std::ostringstream detail;
  std::uint64_t errors = anomalies + synthesis_failures;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Client& c = *bots[i].client;
    errors += c.stats().errors_received;
    if (!c.joined()) {
      ++errors;
      if (detail.tellp() < 400) detail << "bot" << i << ": " << to_string(c.state()) << " " << c.last_disconnect_reason() << "; ";
    }
  }
  if (anomalies) detail << anomalies << " updates beyond what was sent; ";
  report.errors = errors;
  report.error_detail = detail.str();
  for (Bot& bot : bots) bot.client->stop();
  io.restart();
  io.run_for(std::chrono::milliseconds(50));
  bots.clear();
  if (remove_cache) {
    std::error_code ec;
    std::filesystem::remove_all(cache, ec);
  }
  return report;
}

std::string LoadReport::to_json() const {
  google::protobuf::Struct s;
  auto& f = *s.mutable_fields();
  auto num = [&](const char* key, double v) { f[key].set_number_value(v); };
  num("bots", bots);
  num("joined", joined);
  num("seconds", seconds);
  num("updates_sent", static_cast<double>(updates_sent));
  num("deliveries", static_cast<double>(deliveries));
  num("expected_deliveries", static_cast<double>(expected));
  num("lost", static_cast<double>(lost));
  num("deliveries_per_s", deliveries_per_s);
  num("latency_p50_ms", latency_p50_ms);
  num("latency_p90_ms", latency_p90_ms);
  num("latency_p99_ms", latency_p99_ms);
  num("latency_max_ms", latency_max_ms);
  num("update_frame_bytes", update_frame_bytes);
  num("bytes_per_avatar_per_s", bytes_per_avatar_per_s);
  num("pose_stream_bytes_per_avatar_per_s", pose_stream_bytes_per_avatar_per_s);
  num("pose_stream_ratio", pose_stream_ratio);
  num("skeleton_segments", skeleton_segments);
  num("cold_first_pose_ms", cold_first_pose_ms);
  num("warm_first_pose_ms_median", warm_first_pose_ms_median);
  num("warm_first_pose_ms_max", warm_first_pose_ms_max);
  num("database_download_ms", database_download_ms);
  num("database_bytes", static_cast<double>(database_bytes));
  num("database_bytes_other_bots", static_cast<double>(database_bytes_other_bots));
  num("errors", static_cast<double>(errors));
  f["error_detail"].set_string_value(error_detail);
  std::string out;
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  (void)google::protobuf::util::MessageToJsonString(s, &out, print);
  return out;
}

std::string LoadReport::to_text() const {
  std::ostringstream o;
  o << "bots " << joined << "/" << bots << " joined, window " << seconds << " s\n"
    << "updates sent " << updates_sent << ", deliveries " << deliveries << " of " << expected << " (lost " << lost
    << "), " << static_cast<std::uint64_t>(deliveries_per_s) << " deliveries/s\n"
    << "latency ms p50 " << latency_p50_ms << " p90 " << latency_p90_ms << " p99 " << latency_p99_ms << " max "
    << latency_max_ms << "\n"
    << "update frame " << update_frame_bytes << " B, " << bytes_per_avatar_per_s << " B/avatar/s; pose streaming ("
    << skeleton_segments << " segments at 20 Hz) " << pose_stream_bytes_per_avatar_per_s << " B/avatar/s: ratio "
    << pose_stream_ratio << "x\n"
    << "first pose: cold " << cold_first_pose_ms << " ms (database " << database_bytes << " B in "
    << database_download_ms << " ms), warm median " << warm_first_pose_ms_median << " ms max "
    << warm_first_pose_ms_max << " ms; database bytes to the other bots " << database_bytes_other_bots << "\n"
    << "errors " << errors << (error_detail.empty() ? "" : " (" + error_detail + ")") << "\n";
  return o.str();
}

}  // namespace interpose::client
