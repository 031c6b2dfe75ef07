#include "interpose/client/load_generator.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <thread>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>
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
  std::size_t thread = 0;
  std::atomic<std::uint32_t> avatar{0};
  std::atomic<bool> pose_done{false};
  std::atomic<bool> stopped{false};
  Clock::time_point started{};
  double first_pose_ms = -1;  // valid once pose_done (release/acquire)
  std::mt19937 rng;
};

// Per io thread: no sharing on the receive path.
struct ThreadTotals {
  std::uint64_t deliveries = 0, anomalies = 0, synthesis_failures = 0, window_sent = 0;
  // Wire size of relayed updates, measured by one receiver per sender (every
  // receiver gets the same frame, so the mean is the same and ByteSizeLong
  // runs once per update instead of once per delivery).
  double frame_bytes = 0;
  std::uint64_t frames_measured = 0;
  std::vector<float> latencies_ms;
  std::string kind_error;  // the first bot whose database cannot take --kind
};

double percentile(std::vector<float>& sorted, double p) {
  if (sorted.empty()) return 0;
  const std::size_t i = std::min(sorted.size() - 1, static_cast<std::size_t>(p * static_cast<double>(sorted.size())));
  return sorted[i];
}

std::int64_t ns(Clock::time_point t) { return t.time_since_epoch().count(); }

constexpr const char* kReachKind = "reach";
constexpr const char* kWalkKind = "walk";

// Empty when `kind` can be generated for `db`, otherwise what is missing.
std::string kind_error(const std::string& kind, const motion::Database& db) {
  if (kind == kReachKind) return {};
  if (kind == kWalkKind) {
    const motion::MotionGrid* g = db.find_grid(wire::kWalkGridName);
    if (g && g->grid.dimensions() == 1) return {};
    return "--kind walk: the served database has no 1-D grid 'walk'";
  }
  return "unknown --kind '" + kind + "' (reach | walk)";
}

}  // namespace

LoadReport run_load(const LoadOptions& options) {
  namespace asio = boost::asio;
  LoadReport report;
  report.bots = options.bots;
  std::filesystem::path cache = options.cache_dir;
  bool remove_cache = false;
  if (cache.empty()) {
    std::random_device rd;
    cache = std::filesystem::temp_directory_path() / ("interpose-bots-" + std::to_string(rd()));
    remove_cache = true;
  }
  const std::uint32_t n = std::max<std::uint32_t>(1, options.bots);
  const std::size_t threads = std::clamp<std::size_t>(options.threads, 1, 64);
  std::vector<std::unique_ptr<asio::io_context>> ios;
  std::vector<asio::executor_work_guard<asio::io_context::executor_type>> guards;
  for (std::size_t t = 0; t < threads; ++t) {
    ios.push_back(std::make_unique<asio::io_context>(1));
    guards.push_back(asio::make_work_guard(*ios.back()));
  }
  std::vector<Bot> bots(n);
  std::vector<ThreadTotals> totals(threads);
  std::vector<std::uint32_t> bot_of_avatar;  // by avatar id (server ids are small and dense); n = none
  // The two lowest joined bots: measurer[0] measures every sender's frame
  // sizes but its own, measurer[1] measurer[0]'s. Set, like bot_of_avatar,
  // before any update is sent.
  std::array<std::uint32_t, 2> measurer{n, n};
  // [receiver * n + sender]: a receiver's row is touched by its own thread
  // only and stays in its cache while it drains a read of many senders'
  // updates (perf: sender-major, this load was 43 % of the bookkeeping).
  std::vector<std::uint32_t> received(static_cast<std::size_t>(n) * n, 0);
  // Ring of send times per bot: ~10 s of updates in flight (power of two).
  std::size_t ring = 16;
  while (static_cast<double>(ring) < options.rate_hz * 10.0 + 16.0) ring *= 2;
  const std::size_t ring_mask = ring - 1;
  // Written by each sender's thread, read by every receiver: flat arrays (not
  // in Bot, 5 KB apart) so the receivers' lookups stay in cache.
  std::vector<std::atomic<std::uint64_t>> sent_count(n);                         // updates sent per bot
  std::vector<std::atomic<std::int64_t>> send_times(static_cast<std::size_t>(n) * ring);  // [bot * ring + k % ring], ns
  const double expected_guess = options.rate_hz * static_cast<double>(n) * static_cast<double>(n - 1) *
                                std::chrono::duration<double>(options.duration).count();
  for (ThreadTotals& t : totals)
    t.latencies_ms.reserve(static_cast<std::size_t>(std::min(expected_guess * 1.1 / static_cast<double>(threads), 5e7)));
  std::atomic<std::int64_t> window_start{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> window_end{std::numeric_limits<std::int64_t>::max()};
  std::atomic<bool> sending{false};

  // An update of options.kind for the bot's served database. A kind that
  // database cannot take (the first-pose check counted it as an error) gives
  // an update without a kind, which send_update refuses: nothing is sent.
  auto make_update = [&](Bot& bot) {
    pb::ParameterUpdate update;
    std::string error;
    const motion::Database* db = bot.client ? bot.client->database() : nullptr;
    if (!db || !kind_error(options.kind, *db).empty()) return update;
    if (options.kind == kWalkKind) {
      // A generic message over the walk grid's slope axis (a 1-D cycle grid).
      const std::size_t grid = *db->find_grid_index(wire::kWalkGridName);
      const motion::GridAxis axis = db->grids()[grid].grid.axis(0);
      const float slope[1] = {std::uniform_real_distribution<float>(axis.origin, axis.last())(bot.rng)};
      *update.mutable_generic() = *wire::make_generic(static_cast<std::uint32_t>(grid), slope, &error);
    } else {
      // Targets inside the served database's reach grid, 1 mm in from its
      // bounds so that millimetre quantization never lands outside (which
      // the server would clamp and answer with a warning).
      using Uniform = std::uniform_real_distribution<float>;
      std::array<Uniform, 3> axis{Uniform(-0.6f, 0.0f), Uniform(0.8f, 1.6f), Uniform(0.1f, 0.6f)};
      if (const motion::MotionGrid* g = db->find_grid(wire::kReachGridName); g && g->grid.dimensions() == 3)
        for (std::size_t d = 0; d < 3; ++d)
          axis[d] = Uniform(g->grid.axis(d).origin + 0.001f, g->grid.axis(d).last() - 0.001f);
      *update.mutable_reach_pose() =
          *wire::make_reach_pose({axis[0](bot.rng), axis[1](bot.rng), axis[2](bot.rng)}, &error);
    }
    return update;
  };

  // On the bot's thread, when it has joined: its first pose (own avatar from
  // a local update: what a new client shows at once).
  auto first_pose = [&](std::uint32_t i) {
    Bot& b = bots[i];
    if (b.pose_done.load(std::memory_order_relaxed) || !b.client->synthesizer()) return;
    const motion::Database& db = *b.client->database();
    motion::Pose pose(db.skeleton().segment_count());
    pb::ParameterUpdate update = make_update(b);
    update.set_start_ms(1);
    if (std::string why = kind_error(options.kind, db); !why.empty()) {
      ++totals[b.thread].synthesis_failures;
      if (totals[b.thread].kind_error.empty()) totals[b.thread].kind_error = std::move(why);
    } else if (b.client->synthesizer()->synthesize(update, 1.0, pose.view())) {
      b.first_pose_ms = ms_since(b.started, Clock::now());
    } else {
      ++totals[b.thread].synthesis_failures;
    }
    b.avatar.store(b.client->avatar());
    b.pose_done.store(true, std::memory_order_release);
  };

  auto start_bot = [&](std::uint32_t i) {
    Bot& bot = bots[i];
    bot.thread = i % threads;
    bot.rng.seed(1234 + i);
    ClientOptions co;
    co.host = options.host;
    co.port = options.port;
    co.room = options.room;
    co.name = "bot" + std::to_string(i);
    co.cache_dir = cache;
    co.reconnect = false;
    co.keep_replicas = options.keep_replicas;
    co.ping_interval = std::chrono::milliseconds(2000);
    asio::io_context& io = *ios[bot.thread];
    bot.client = std::make_unique<Client>(io.get_executor(), co);
    bot.timer = std::make_unique<asio::steady_timer>(io);
    bot.client->on_state_change = [&, i](ClientState state) {
      if (state == ClientState::kJoined) first_pose(i);
      if (state == ClientState::kStopped) bots[i].stopped.store(true);
    };
    ThreadTotals& mine = totals[bot.thread];
    bot.client->on_update = [&, i](const pb::ParameterUpdate& update) {
      const auto now = Clock::now();
      if (update.avatar() >= bot_of_avatar.size() || bot_of_avatar[update.avatar()] == n) return;
      const std::uint32_t s = bot_of_avatar[update.avatar()];
      const std::uint32_t k = received[static_cast<std::size_t>(i) * n + s]++;
      const std::uint64_t sent = sent_count[s].load(std::memory_order_acquire);
      if (k >= sent || sent - k > ring) {  // beyond what was sent, or older than the ring
        ++mine.anomalies;
        return;
      }
      const std::int64_t sent_at = send_times[s * ring + (k & ring_mask)].load(std::memory_order_relaxed);
      if (sent_at >= window_start.load(std::memory_order_relaxed) && sent_at < window_end.load(std::memory_order_relaxed)) {
        ++mine.deliveries;
        mine.latencies_ms.push_back(static_cast<float>(static_cast<double>(ns(now) - sent_at) / 1e6));
        if (i == measurer[s == measurer[0] ? 1 : 0]) {
          mine.frame_bytes += static_cast<double>(frame_size(update));
          ++mine.frames_measured;
        }
      }
    };
    asio::post(io, [&, i] {
      bots[i].started = Clock::now();
      bots[i].client->start();
    });
  };

  // io threads (each bot lives on one of them; the main thread only
  // orchestrates, through post() and atomics).
  std::vector<std::thread> workers;
  for (std::size_t t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      asio::io_context& io = *ios[t];
      if (options.poll_interval.count() <= 0) {
        io.run();
        return;
      }
      while (!io.stopped()) {
        // Bounded: poll() alone keeps running while traffic keeps arriving.
        for (int k = 0; k < 100000 && io.poll_one() > 0; ++k) {
        }
        std::this_thread::sleep_for(options.poll_interval);
      }
    });
  auto wait_until = [&](auto pred, Clock::time_point deadline) {
    while (!pred() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return pred();
  };
  auto settled = [&](std::uint32_t i) { return bots[i].pose_done.load(std::memory_order_acquire) || bots[i].stopped.load(); };

  const auto connect_deadline = Clock::now() + options.connect_timeout;
  start_bot(0);
  wait_until([&] { return settled(0); }, connect_deadline);
  for (std::uint32_t i = 1; i < n; ++i) start_bot(i);
  wait_until([&] {
    for (std::uint32_t i = 0; i < n; ++i)
      if (!settled(i)) return false;
    return true;
  }, connect_deadline);

  for (std::uint32_t i = 0; i < n; ++i) {
    if (!bots[i].pose_done.load(std::memory_order_acquire)) continue;
    ++report.joined;
    const std::uint32_t avatar = bots[i].avatar.load();
    if (avatar >= bot_of_avatar.size()) bot_of_avatar.resize(avatar + 1, n);
    bot_of_avatar[avatar] = i;
    if (measurer[0] == n)
      measurer[0] = i;
    else if (measurer[1] == n)
      measurer[1] = i;
  }
  std::vector<double> warm;
  for (std::uint32_t i = 1; i < n; ++i)
    if (bots[i].pose_done.load(std::memory_order_acquire) && bots[i].first_pose_ms >= 0) warm.push_back(bots[i].first_pose_ms);
  if (bots[0].pose_done.load(std::memory_order_acquire)) report.cold_first_pose_ms = bots[0].first_pose_ms;
  std::sort(warm.begin(), warm.end());
  if (!warm.empty()) {
    report.warm_first_pose_ms_max = warm.back();
    report.warm_first_pose_ms_median = warm[warm.size() / 2];
  }
  // Let every Joined/AvatarJoined settle before anyone sends.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  // Senders: one timer per bot at rate_hz, random phase, on the bot's thread.
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options.rate_hz));
  std::function<void(std::uint32_t)> arm = [&](std::uint32_t i) {
    Bot& bot = bots[i];
    bot.timer->expires_at(bot.timer->expiry() + period);
    bot.timer->async_wait([&, i](boost::system::error_code ec) {
      if (ec || !sending.load(std::memory_order_relaxed)) return;
      Bot& b = bots[i];
      if (b.client->joined()) {
        std::string error;
        const auto now = Clock::now();
        const std::uint64_t k = sent_count[i].load(std::memory_order_relaxed);
        send_times[i * ring + (k & ring_mask)].store(ns(now), std::memory_order_relaxed);
        // Published before the bytes leave: a receiver on another thread may
        // get the update before send_update returns.
        sent_count[i].store(k + 1, std::memory_order_release);
        if (!b.client->send_update(make_update(b), &error)) {
          sent_count[i].store(k, std::memory_order_release);
        } else if (ns(now) >= window_start.load(std::memory_order_relaxed) &&
                   ns(now) < window_end.load(std::memory_order_relaxed)) {
          ++totals[b.thread].window_sent;
        }
      }
      arm(i);
    });
  };
  sending = true;
  const auto t0 = Clock::now();
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!bots[i].pose_done.load(std::memory_order_acquire)) continue;
    const auto first = t0 + std::chrono::duration_cast<Clock::duration>(
                                period * std::uniform_real_distribution<double>(0, 1)(bots[i].rng));
    asio::post(*ios[bots[i].thread], [&, i, first] {
      bots[i].timer->expires_at(first - period);
      arm(i);
    });
  }
  std::this_thread::sleep_until(t0 + options.warmup);
  const auto start = Clock::now();
  window_end.store(ns(start + options.duration));
  window_start.store(ns(start));
  std::this_thread::sleep_until(start + options.duration);
  sending = false;
  std::this_thread::sleep_for(options.drain);

  // Stop everything, then read the totals (no thread runs any more).
  for (std::uint32_t i = 0; i < n; ++i)
    asio::post(*ios[bots[i].thread], [&, i] { bots[i].timer->cancel(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (auto& io : ios) io->stop();
  for (auto& w : workers) w.join();

  report.database_bytes = bots[0].client->stats().database_bytes_received;
  if (bots[0].pose_done.load())
    report.database_download_ms = ms_since(bots[0].client->stats().connect_started, bots[0].client->stats().database_ready);
  for (std::uint32_t i = 1; i < n; ++i) report.database_bytes_other_bots += bots[i].client->stats().database_bytes_received;
  if (report.joined > 0)
    for (const Bot& bot : bots)
      if (bot.client->database()) {
        report.skeleton_segments = static_cast<std::uint32_t>(bot.client->database()->skeleton().segment_count());
        break;
      }

  std::uint64_t window_sent = 0, deliveries = 0, anomalies = 0, synthesis_failures = 0;
  double frame_bytes_sum = 0;
  std::uint64_t frames_measured = 0;
  std::vector<float> latencies_ms;
  for (ThreadTotals& t : totals) {
    window_sent += t.window_sent;
    deliveries += t.deliveries;
    anomalies += t.anomalies;
    synthesis_failures += t.synthesis_failures;
    frame_bytes_sum += t.frame_bytes;
    frames_measured += t.frames_measured;
    latencies_ms.insert(latencies_ms.end(), t.latencies_ms.begin(), t.latencies_ms.end());
    t.latencies_ms = {};
  }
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
  report.update_frame_bytes = frames_measured ? frame_bytes_sum / static_cast<double>(frames_measured) : 0;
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
  if (anomalies) detail << anomalies << " updates beyond what was sent or older than the send-time ring; ";
  for (const ThreadTotals& t : totals)
    if (!t.kind_error.empty()) {
      detail << t.kind_error << "; ";
      break;
    }
  report.errors = errors;
  report.error_detail = detail.str();
  bots.clear();  // closes the sockets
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
