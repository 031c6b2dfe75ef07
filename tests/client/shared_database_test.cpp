// Clients of one process share one decoded database per id
// (client::DatabaseRegistry), against a real in-process server on loopback.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <future>
#include <set>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>

#include "client_test_support.h"
#include "default_database.h"
#include "interpose/client/database_registry.h"
#include "interpose/client/scenario.h"
#include "interpose/wire/digest.h"
#include "interpose/wire/quantize.h"

namespace interpose::testing {
namespace {

namespace asio = boost::asio;
using client::DatabaseRegistry;

bool bit_identical(const motion::Pose& a, const motion::Pose& b) {
  return a.view().floats().size() == b.view().floats().size() &&
         std::memcmp(a.view().floats().data(), b.view().floats().data(), a.view().floats().size_bytes()) == 0;
}

pb::ParameterUpdate reach(float x, float y, float z) {
  pb::ParameterUpdate update;
  std::string error;
  *update.mutable_reach_pose() = *wire::make_reach_pose({x, y, z}, &error);
  return update;
}

// What the load generator calls a first pose: the client's own synthesis of
// a local update.
::testing::AssertionResult first_pose(const client::Client& c, motion::Pose* pose) {
  if (!c.joined() || !c.synthesizer()) return ::testing::AssertionFailure() << "not joined";
  *pose = motion::Pose(c.database()->skeleton().segment_count());
  std::string detail;
  if (!c.synthesizer()->synthesize(reach(-0.3f, 1.2f, 0.4f), 1.0, pose->view(), &detail))
    return ::testing::AssertionFailure() << detail;
  if (const char* why = motion::validate_pose(pose->view())) return ::testing::AssertionFailure() << why;
  return ::testing::AssertionSuccess();
}

// ---- the registry alone ---------------------------------------------------------

std::shared_ptr<const motion::Database> demo() {
  return std::make_shared<const motion::Database>(test::make_demo_database(2, 4));
}

TEST(DatabaseRegistry, HoldsOnlyWeakReferencesAndKeepsTheFirstPublished) {
  auto registry = std::make_shared<DatabaseRegistry>();
  const std::string id(32, 'a');
  EXPECT_EQ(registry->find(id), nullptr);
  auto first = demo();
  EXPECT_EQ(registry->publish(id, first), first);
  auto second = demo();
  EXPECT_EQ(registry->publish(id, second), first);  // converges on the live one
  EXPECT_EQ(registry->find(id), first);
  ASSERT_EQ(registry->live().size(), 1u);
  EXPECT_EQ(registry->live()[0].first, id);
  std::weak_ptr<const motion::Database> weak = first;
  first.reset();
  EXPECT_TRUE(weak.expired());  // the registry did not keep it
  EXPECT_EQ(registry->find(id), nullptr);
  EXPECT_TRUE(registry->live().empty());
  EXPECT_EQ(registry->live_count(), 0u);
  EXPECT_EQ(registry->publish(id, second), second);  // an expired entry is replaced
}

TEST(DatabaseRegistry, OneClaimPerIdAndWaitersWakeOnPublishOrRelease) {
  auto registry = std::make_shared<DatabaseRegistry>();
  asio::io_context io;
  const std::string id(32, 'b');
  DatabaseRegistry::Ticket claim = registry->claim(id);
  ASSERT_TRUE(claim);
  EXPECT_FALSE(registry->claim(id));
  EXPECT_TRUE(registry->claim(std::string(32, 'c')));  // other ids are independent (released at once)
  int woken = 0;
  DatabaseRegistry::Ticket a = registry->wait(id, io.get_executor(), [&] { ++woken; });
  DatabaseRegistry::Ticket b = registry->wait(id, io.get_executor(), [&] { ++woken; });
  EXPECT_EQ(registry->waiting_count(), 2u);
  b.reset();  // a cancelled wait is never woken
  EXPECT_EQ(registry->waiting_count(), 1u);
  io.poll();
  EXPECT_EQ(woken, 0);
  auto database = demo();
  registry->publish(id, database);
  EXPECT_EQ(woken, 0);  // posted, never inline
  io.restart();
  io.poll();
  EXPECT_EQ(woken, 1);
  claim.reset();
  EXPECT_FALSE(registry->claim(id));  // live: find() it instead

  // A claim ending without a database wakes its waiters too, and frees the id.
  const std::string other(32, 'd');
  claim = registry->claim(other);
  a = registry->wait(other, io.get_executor(), [&] { ++woken; });
  claim.reset();
  io.restart();
  io.poll();
  EXPECT_EQ(woken, 2);
  EXPECT_TRUE(registry->claim(other));
  // Without a claim a wait wakes at once (posted).
  a = registry->wait(std::string(32, 'e'), io.get_executor(), [&] { ++woken; });
  io.restart();
  io.poll();
  EXPECT_EQ(woken, 3);
}

// ---- Clients --------------------------------------------------------------------

class SharedDatabase : public ::testing::Test {
 protected:
  void SetUp() override {
    // Every Client of the other tests is gone: nothing is shared yet.
    ASSERT_EQ(DatabaseRegistry::process()->live_count(), 0u);
  }
  std::unique_ptr<client::Client> make(asio::io_context& io, const std::filesystem::path& cache, const std::string& name) {
    auto c = std::make_unique<client::Client>(io.get_executor(), client_options(server_.port(), cache, name));
    c->start();
    return c;
  }
  TestServer server_;
  asio::io_context io_;
};

TEST_F(SharedDatabase, TwoColdClientsDownloadOnceAndShareOneObjectUntilTheLastGoes) {
  const std::string& id = server_.database().id();
  const std::uint64_t size = server_.database().bytes().size();
  TempDir cache;
  std::weak_ptr<const motion::Database> weak;
  {
    // Both reach the point of downloading before either has the database:
    // the test holds the download claim meanwhile, as a third client would.
    DatabaseRegistry::Ticket held = DatabaseRegistry::process()->claim(id);
    ASSERT_TRUE(held);
    auto a = make(io_, cache.path(), "a");
    auto b = make(io_, cache.path(), "b");
    ASSERT_TRUE(run_until(io_, [&] { return DatabaseRegistry::process()->waiting_count() == 2; }))
        << client::to_string(a->state()) << " / " << client::to_string(b->state());
    EXPECT_EQ(a->state(), client::ClientState::kDownloading);
    EXPECT_EQ(b->state(), client::ClientState::kDownloading);
    EXPECT_EQ(server_.server().stats().database_bytes_served, 0u);
    held.reset();  // no database came of it: one of them downloads, the other waits for that
    ASSERT_TRUE(run_until(io_, [&] { return a->joined() && b->joined(); }))
        << a->last_disconnect_reason() << " / " << b->last_disconnect_reason();
    EXPECT_EQ(server_.server().stats().database_bytes_served, size);
    EXPECT_EQ(a->stats().database_bytes_received + b->stats().database_bytes_received, size);
    EXPECT_EQ(a->stats().databases_shared + b->stats().databases_shared, 1u);  // the one that waited
    EXPECT_EQ(a->stats().databases_from_cache + b->stats().databases_from_cache, 0u);
    ASSERT_NE(a->database(), nullptr);
    EXPECT_EQ(a->database(), b->database());
    EXPECT_EQ(b->database_id(), id);
    EXPECT_NE(a->synthesizer(), b->synthesizer());  // per client: it has scratch
    motion::Pose pa, pb_;
    EXPECT_TRUE(first_pose(*a, &pa));
    EXPECT_TRUE(first_pose(*b, &pb_));
    EXPECT_TRUE(bit_identical(pa, pb_));
    weak = DatabaseRegistry::process()->find(id);
    EXPECT_EQ(weak.lock().get(), a->database());
  }
  EXPECT_TRUE(weak.expired());  // freed with its last client
  EXPECT_EQ(DatabaseRegistry::process()->find(id), nullptr);

  // Nothing in memory any more: the next client reads the disk cache the
  // downloader wrote, ...
  auto c = make(io_, cache.path(), "c");
  ASSERT_TRUE(run_until(io_, [&] { return c->joined(); })) << c->last_disconnect_reason();
  EXPECT_EQ(c->stats().databases_from_cache, 1u);
  EXPECT_EQ(c->stats().databases_shared, 0u);
  EXPECT_EQ(c->stats().database_bytes_received, 0u);
  EXPECT_EQ(server_.server().stats().database_bytes_served, size);
  c.reset();
  // ... and one with a cold cache downloads again.
  TempDir cold;
  auto d = make(io_, cold.path(), "d");
  ASSERT_TRUE(run_until(io_, [&] { return d->joined(); })) << d->last_disconnect_reason();
  EXPECT_EQ(d->stats().database_bytes_received, size);
  EXPECT_EQ(d->stats().databases_shared, 0u);
  EXPECT_EQ(server_.server().stats().database_bytes_served, 2 * size);
}

// Records the Hello a client sends: the ids it offers.
class HelloRecorder {
 public:
  explicit HelloRecorder(asio::io_context& io) : acceptor_(io, {asio::ip::address_v4::loopback(), 0}), socket_(io) {
    acceptor_.async_accept(socket_, [this](boost::system::error_code ec) {
      if (!ec) read();
    });
  }
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  const std::optional<pb::Hello>& hello() const { return hello_; }

 private:
  void read() {
    socket_.async_read_some(asio::buffer(buffer_), [this](boost::system::error_code ec, std::size_t n) {
      if (ec) return;
      decoder_.feed({buffer_.data(), n});
      pb::Envelope envelope;
      if (decoder_.next(&envelope) == wire::FrameDecoder::Result::kMessage) {
        hello_ = envelope.hello();
        return;
      }
      read();
    });
  }
  asio::ip::tcp::acceptor acceptor_;
  asio::ip::tcp::socket socket_;
  std::array<char, 4096> buffer_{};
  wire::FrameDecoder decoder_{1 << 20};
  std::optional<pb::Hello> hello_;
};

TEST_F(SharedDatabase, AnIdHeldOnlyInMemoryIsOfferedAndCostsNoBytes) {
  const std::string& id = server_.database().id();
  TempDir cache, empty;
  auto first = make(io_, cache.path(), "first");
  ASSERT_TRUE(run_until(io_, [&] { return first->joined(); })) << first->last_disconnect_reason();
  const std::uint64_t served = server_.server().stats().database_bytes_served;

  // The id is in no cache dir of the second client, only in memory: its Hello offers it all the same.
  HelloRecorder recorder(io_);
  auto options = client_options(recorder.port(), empty.path(), "offering");
  client::Client offering(io_.get_executor(), options);
  offering.start();
  ASSERT_TRUE(run_until(io_, [&] { return recorder.hello().has_value(); }));
  ASSERT_EQ(recorder.hello()->cached_database_ids_size(), 1);
  EXPECT_EQ(recorder.hello()->cached_database_ids(0), id);

  // Against the server: no chunk, no disk, the first client's object.
  auto second = make(io_, empty.path(), "second");
  ASSERT_TRUE(run_until(io_, [&] { return second->joined(); })) << second->last_disconnect_reason();
  EXPECT_EQ(second->stats().database_bytes_received, 0u);
  EXPECT_EQ(second->stats().chunks_received, 0u);
  EXPECT_EQ(second->stats().databases_from_cache, 0u);
  EXPECT_EQ(second->stats().databases_shared, 1u);
  EXPECT_EQ(server_.server().stats().database_bytes_served, served);
  EXPECT_EQ(second->database(), first->database());
  EXPECT_TRUE(client::DatabaseCache(empty.path()).ids().empty());  // shared, not copied to its cache dir
  motion::Pose pose;
  EXPECT_TRUE(first_pose(*second, &pose));
}

// Runs f on io's thread and returns its result.
template <class F>
auto on(asio::io_context& io, F f) {
  std::packaged_task<decltype(f())()> task(std::move(f));
  auto result = task.get_future();
  asio::post(io, [&task] { task(); });
  return result.get();
}

TEST_F(SharedDatabase, ClientsOnTwoIoThreadsShareTheDatabaseAndSynthesizeConcurrentlyToTheSameBits) {
  // Every kind (the default database has their grids), several times each.
  static const std::shared_ptr<const server::DistributedDatabase> served = [] {
    std::string error;
    auto out = server::DistributedDatabase::Create(default_database(), {"default", "embedded", "tests"}, 32 * 1024, &error);
    EXPECT_TRUE(out) << error;
    return out;
  }();
  TestServer server(test_config(), served);
  TempDir cache;
  std::array<asio::io_context, 2> ios;
  std::vector<asio::executor_work_guard<asio::io_context::executor_type>> guards;
  std::vector<std::thread> io_threads;
  for (asio::io_context& io : ios) {
    guards.push_back(asio::make_work_guard(io));
    io_threads.emplace_back([&io] { io.run(); });
  }
  std::array<std::unique_ptr<client::Client>, 2> clients;
  for (std::size_t i = 0; i < 2; ++i)
    on(ios[i], [&, i] {
      clients[i] = std::make_unique<client::Client>(ios[i].get_executor(),
                                                    client_options(server.port(), cache.path(), "t" + std::to_string(i)));
      clients[i]->start();
      return 0;
    });
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  auto joined = [&](std::size_t i) { return on(ios[i], [&, i] { return clients[i]->joined(); }); };
  while (!(joined(0) && joined(1)) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const bool both = joined(0) && joined(1);
  EXPECT_TRUE(both);
  if (both) {
    const motion::Database* database = on(ios[0], [&] { return clients[0]->database(); });
    EXPECT_EQ(on(ios[1], [&] { return clients[1]->database(); }), database);
    EXPECT_EQ(server.server().stats().database_bytes_served, served->bytes().size());

    // References, one thread, a Synthesizer of the test's own.
    struct Case {
      pb::ParameterUpdate update;
      double time_ms;
      motion::Pose pose;
    };
    std::vector<Case> cases;
    std::set<pb::ParameterUpdate::KindCase> kinds;
    client::Scenario scenario("mixed", 7);
    const client::Synthesizer reference(*database);
    for (int k = 0; k < 7; ++k) {
      pb::ParameterUpdate update = scenario.next(*database);
      kinds.insert(update.kind_case());
      update.set_start_ms(1000);
      for (double t : {900.0, 1400.0, 2600.0}) {
        Case c{update, t, motion::Pose(reference.segment_count())};
        std::string detail;
        ASSERT_TRUE(reference.synthesize(c.update, t, c.pose.view(), &detail)) << detail;
        cases.push_back(std::move(c));
      }
    }
    // The kinds whose runtimes use the Synthesizer's scratch among them.
    for (auto kind : {pb::ParameterUpdate::kReachMotion, pb::ParameterUpdate::kWrite, pb::ParameterUpdate::kHelix})
      EXPECT_EQ(kinds.count(kind), 1u) << kind;
    // Both clients on their io threads and two more threads with their own
    // Synthesizer, all at once over the one database.
    std::atomic<int> mismatches{0}, failures{0};
    auto run = [&](const client::Synthesizer& synthesizer) {
      motion::Pose pose(synthesizer.segment_count());
      for (int round = 0; round < 3; ++round)
        for (const Case& c : cases) {
          if (!synthesizer.synthesize(c.update, c.time_ms, pose.view())) ++failures;
          else if (!bit_identical(pose, c.pose)) ++mismatches;
        }
    };
    std::vector<std::future<void>> io_runs;
    for (std::size_t i = 0; i < 2; ++i) {
      auto task = std::make_shared<std::packaged_task<void()>>([&, i] { run(*clients[i]->synthesizer()); });
      io_runs.push_back(task->get_future());
      asio::post(ios[i], [task] { (*task)(); });
    }
    std::vector<std::thread> extra;
    for (int t = 0; t < 2; ++t)
      extra.emplace_back([&] {
        const client::Synthesizer own(*database);
        run(own);
      });
    for (auto& f : io_runs) f.get();
    for (std::thread& t : extra) t.join();
    EXPECT_EQ(failures.load(), 0);
    EXPECT_EQ(mismatches.load(), 0);
  }
  for (std::size_t i = 0; i < 2; ++i) on(ios[i], [&, i] {
      clients[i].reset();
      return 0;
    });
  guards.clear();
  for (std::thread& t : io_threads) t.join();
  EXPECT_EQ(DatabaseRegistry::process()->live_count(), 0u);
}

}  // namespace
}  // namespace interpose::testing
