// The physical floor of the server's fan-out on this machine: one thread
// writing a small frame to each of N loopback TCP connections, reader threads
// waiting in epoll_wait on the other ends. Plain POSIX sockets, no Asio and no
// interpose code, so the figures are the kernel's (TCP, loopback, wake-ups),
// the least that relaying one update to N members over N connections can cost
// here. The server's own figures are in BENCHMARKS.md "## Network".
//
// Every connection: 127.0.0.1, TCP_NODELAY and O_NONBLOCK on both ends (as
// interpose-server and its clients), SO_LINGER 0 so that the many set-ups of a
// run leave no TIME_WAIT behind. Each benchmark warms its connections with
// kWarmupRounds untimed rounds first (new connections ACK every segment at
// once, "quickack"; the server's long-lived ones have left that mode).
//
// Counters (all per socket write unless named otherwise; us = microseconds):
//   per_member_us    wall time of an iteration / N (writes + last delivery)
//   per_frame_us     wall time / frames delivered (N x K)
//   sender_cpu_us    writer thread CPU per write: sendmsg plus, on loopback,
//                    the receiver's TCP receive and wake-up, which the kernel
//                    runs inline in the sender's context
//   receiver_cpu_us  reader threads' CPU per delivered write (epoll_wait,
//                    recv, the ACK the read sends back)
//   frames_per_wake  frames delivered per epoll_wait that returned events
//
// Unpinned, when the other core is busy the kernel was seen (ps -L psr) to run
// the reader on the writer's CPU, so the two sides take turns on one core (a
// socket's data-ready wake-up is a "sync" wake-up, which favours the waker's
// CPU); the pinned variants (writer on one CPU, readers on another) show what
// overlapping them gives.
#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <sched.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pthread.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

namespace {

// A relayed reach update is 21.6 bytes on the wire (BENCHMARKS.md, Network).
constexpr std::size_t kFrameBytes = 20;
constexpr std::size_t kMaxBatch = 64;  // frames per write, BM_FanOutBatched's K
constexpr int kWarmupRounds = 32;
// Bound on every wait: a lost frame reports an error instead of hanging.
constexpr auto kTimeout = std::chrono::seconds(5);

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = o.fd_;
      o.fd_ = -1;
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

double thread_cpu_seconds(clockid_t clock) {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Raises RLIMIT_NOFILE's soft limit to the hard one when `needed` descriptors
// do not fit under it. Returns an error text, empty on success.
std::string ensure_fd_limit(std::size_t needed) {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0) return errno_text("getrlimit(RLIMIT_NOFILE)");
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur < needed) {
    if (limit.rlim_max != RLIM_INFINITY && limit.rlim_max < needed)
      return "needs " + std::to_string(needed) + " file descriptors, RLIMIT_NOFILE hard limit is " +
             std::to_string(limit.rlim_max);
    limit.rlim_cur = limit.rlim_max;
    if (::setrlimit(RLIMIT_NOFILE, &limit) != 0) return errno_text("setrlimit(RLIMIT_NOFILE)");
  }
  return {};
}

// The first `count` CPUs the process may run on, empty when it has fewer.
std::vector<int> allowed_cpus(int count) {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE && static_cast<int>(cpus.size()) < count; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  if (static_cast<int>(cpus.size()) < count) cpus.clear();
  return cpus;
}

// Pins a thread to one CPU. Returns an error text, empty on success.
std::string pin(pthread_t thread, int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (const int e = ::pthread_setaffinity_np(thread, sizeof set, &set); e != 0)
    return std::string("pthread_setaffinity_np: ") + std::strerror(e);
  return {};
}

// Pins the calling thread to one CPU for its lifetime, then restores its mask.
class ScopedPin {
 public:
  // Returns an error text, empty on success.
  std::string pin_to(int cpu) {
    if (::pthread_getaffinity_np(::pthread_self(), sizeof saved_, &saved_) != 0) return "pthread_getaffinity_np";
    auto e = pin(::pthread_self(), cpu);
    restore_ = e.empty();
    return e;
  }
  ~ScopedPin() {
    if (restore_) ::pthread_setaffinity_np(::pthread_self(), sizeof saved_, &saved_);
  }

 private:
  cpu_set_t saved_{};
  bool restore_ = false;
};

std::string configure(int fd) {
  const int one = 1;
  const linger no_linger{1, 0};
  if (::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one) != 0) return errno_text("TCP_NODELAY");
  if (::setsockopt(fd, SOL_SOCKET, SO_LINGER, &no_linger, sizeof no_linger) != 0) return errno_text("SO_LINGER");
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) return errno_text("O_NONBLOCK");
  return {};
}

// N connected loopback TCP pairs; senders[i] is connected to receivers[i].
struct Pairs {
  std::vector<Fd> senders, receivers;

  // Returns an error text, empty on success.
  std::string open(std::size_t n) {
    if (auto e = ensure_fd_limit(2 * n + 64); !e.empty()) return e;
    Fd listener(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (listener.get() < 0) return errno_text("socket");
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    if (::bind(listener.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return errno_text("bind");
    if (::listen(listener.get(), 16) != 0) return errno_text("listen");
    if (::getsockname(listener.get(), reinterpret_cast<sockaddr*>(&addr), &len) != 0) return errno_text("getsockname");
    senders.reserve(n);
    receivers.reserve(n);
    // One connect then its accept: the accept queue holds only that peer.
    for (std::size_t i = 0; i < n; ++i) {
      Fd s(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
      if (s.get() < 0) return errno_text("socket");
      if (::connect(s.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return errno_text("connect");
      Fd r(::accept4(listener.get(), nullptr, nullptr, SOCK_CLOEXEC));
      if (r.get() < 0) return errno_text("accept4");
      if (auto e = configure(s.get()); !e.empty()) return e;
      if (auto e = configure(r.get()); !e.empty()) return e;
      senders.push_back(std::move(s));
      receivers.push_back(std::move(r));
    }
    return {};
  }
};

// Writes `bytes` to every socket, one sendmsg each (as the server's gathering
// write). A short write or EAGAIN is an error: the receivers keep up here.
std::string write_all(std::span<const Fd> fds, const char* data, std::size_t bytes) {
  iovec iov{const_cast<char*>(data), bytes};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  for (const Fd& fd : fds) {
    ssize_t w;
    do {
      w = ::sendmsg(fd.get(), &msg, MSG_NOSIGNAL);
    } while (w < 0 && errno == EINTR);
    if (w < 0) return errno_text("sendmsg");
    if (static_cast<std::size_t>(w) != bytes) return "sendmsg: short write";
  }
  return {};
}

// Reader threads, each waiting in epoll_wait on its share of the receivers
// (128 events per wait, as Asio). Level-triggered: one recv per ready socket
// per wake-up, the fewest syscalls; edge-triggered: recv until EAGAIN, as Asio
// must. The writer announces bytes with expect() and waits for them in wait().
class Readers {
 public:
  // Returns an error text, empty on success. `receivers` outlive this object;
  // cpu >= 0 pins every reader thread to that CPU.
  std::string start(std::span<const Fd> receivers, int threads, bool edge, int cpu) {
    for (int t = 0; t < threads; ++t) {
      auto reader = std::make_unique<Reader>();
      reader->epoll = Fd(::epoll_create1(EPOLL_CLOEXEC));
      reader->wake = Fd(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK));
      if (reader->epoll.get() < 0 || reader->wake.get() < 0) return errno_text("epoll_create1/eventfd");
      epoll_event ev{};
      ev.events = EPOLLIN;
      ev.data.fd = reader->wake.get();
      if (::epoll_ctl(reader->epoll.get(), EPOLL_CTL_ADD, reader->wake.get(), &ev) != 0) return errno_text("epoll_ctl");
      for (std::size_t i = static_cast<std::size_t>(t); i < receivers.size(); i += static_cast<std::size_t>(threads)) {
        ev.events = EPOLLIN | (edge ? EPOLLET : 0u);
        ev.data.fd = receivers[i].get();
        if (::epoll_ctl(reader->epoll.get(), EPOLL_CTL_ADD, receivers[i].get(), &ev) != 0)
          return errno_text("epoll_ctl");
      }
      readers_.push_back(std::move(reader));
    }
    for (auto& reader : readers_) {
      Reader* r = reader.get();
      r->thread = std::thread([this, r, edge] { run(*r, edge); });
      if (::pthread_getcpuclockid(r->thread.native_handle(), &r->cpu_clock) != 0) return "pthread_getcpuclockid";
      if (cpu >= 0)
        if (auto e = pin(r->thread.native_handle(), cpu); !e.empty()) return e;
    }
    return {};
  }

  ~Readers() {
    stop_.store(true);
    for (auto& r : readers_) {
      const std::uint64_t one = 1;
      if (r->wake.get() >= 0) {
        const ssize_t w = ::write(r->wake.get(), &one, sizeof one);  // the 200 ms epoll timeout covers a failure
        (void)w;
      }
      if (r->thread.joinable()) r->thread.join();
    }
  }

  void expect(std::uint64_t bytes) { target_.fetch_add(bytes); }

  // Waits until every expected byte arrived. Returns an error text, empty on success.
  std::string wait() {
    std::unique_lock lock(mutex_);
    const bool done = done_.wait_for(lock, kTimeout, [this] { return failed_.load() || received_.load() >= target_.load(); });
    if (failed_.load()) return error_;
    if (!done)
      return "timed out: " + std::to_string(received_.load()) + " of " + std::to_string(target_.load()) + " bytes received";
    return {};
  }

  double cpu_seconds() const {
    double s = 0;
    for (const auto& r : readers_) s += thread_cpu_seconds(r->cpu_clock);
    return s;
  }
  std::uint64_t wakeups() const {
    std::uint64_t n = 0;
    for (const auto& r : readers_) n += r->wakeups.load(std::memory_order_relaxed);
    return n;
  }

 private:
  struct Reader {
    Fd epoll, wake;
    std::thread thread;
    clockid_t cpu_clock{};
    alignas(64) std::atomic<std::uint64_t> wakeups{0};
  };

  void run(Reader& r, bool edge) {
    epoll_event events[128];
    char buffer[64 * 1024];
    while (!stop_.load(std::memory_order_relaxed)) {
      const int n = ::epoll_wait(r.epoll.get(), events, 128, 200);
      if (n < 0) {
        if (errno == EINTR) continue;
        return fail(errno_text("epoll_wait"));
      }
      if (n > 0) r.wakeups.fetch_add(1, std::memory_order_relaxed);
      for (int i = 0; i < n; ++i) {
        const int fd = events[i].data.fd;
        if (fd == r.wake.get()) continue;  // stop_ is checked by the loop
        for (;;) {
          const ssize_t got = ::recv(fd, buffer, sizeof buffer, 0);
          if (got > 0) {
            arrived(static_cast<std::uint64_t>(got));
            if (!edge) break;
          } else if (got == 0) {
            return fail("recv: peer closed");
          } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
            break;
          } else if (errno != EINTR) {
            return fail(errno_text("recv"));
          }
        }
      }
    }
  }

  void arrived(std::uint64_t bytes) {
    const std::uint64_t before = received_.fetch_add(bytes);
    const std::uint64_t target = target_.load();
    if (before < target && before + bytes >= target) {
      // Under the mutex so that the writer cannot miss it between its check and its sleep.
      { std::lock_guard lock(mutex_); }
      done_.notify_one();
    }
  }

  void fail(std::string error) {
    {
      std::lock_guard lock(mutex_);
      if (!failed_.load()) error_ = std::move(error);
      failed_.store(true);
    }
    done_.notify_one();
  }

  std::vector<std::unique_ptr<Reader>> readers_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> target_{0};    // cumulative bytes written
  std::atomic<std::uint64_t> received_{0};  // cumulative bytes received
  std::mutex mutex_;
  std::condition_variable done_;
  std::string error_;  // guarded by mutex_
};

// One iteration: write `frames` frames in one sendmsg to each of N sockets and
// wait until the readers have received them all. `pinned`: the writer on the
// first allowed CPU, the readers on the second.
void run_fan_out(benchmark::State& state, std::size_t n, int reader_threads, bool edge, std::size_t frames,
                 bool pinned = false) {
  if (frames < 1 || frames > kMaxBatch) return state.SkipWithError("frames per write must be in [1, 64]");
  const std::vector<int> cpus = pinned ? allowed_cpus(2) : std::vector<int>{};
  if (pinned && cpus.empty()) return state.SkipWithError("pinned variant needs 2 allowed CPUs");
  ScopedPin writer_pin;
  if (pinned)
    if (auto e = writer_pin.pin_to(cpus[0]); !e.empty()) return state.SkipWithError(e.c_str());
  Pairs pairs;
  if (auto e = pairs.open(n); !e.empty()) return state.SkipWithError(e.c_str());
  Readers readers;
  if (auto e = readers.start(pairs.receivers, reader_threads, edge, pinned ? cpus[1] : -1); !e.empty())
    return state.SkipWithError(e.c_str());
  char frame[kFrameBytes * kMaxBatch];
  std::memset(frame, 0x5a, sizeof frame);
  const std::size_t bytes = kFrameBytes * frames;
  auto round = [&]() -> std::string {
    readers.expect(bytes * n);
    if (auto e = write_all(pairs.senders, frame, bytes); !e.empty()) return e;
    return readers.wait();
  };
  for (int i = 0; i < kWarmupRounds; ++i)
    if (auto e = round(); !e.empty()) return state.SkipWithError(e.c_str());

  const double writer_cpu0 = thread_cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  const double reader_cpu0 = readers.cpu_seconds();
  const std::uint64_t wakeups0 = readers.wakeups();
  const auto wall0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    if (auto e = round(); !e.empty()) {
      state.SkipWithError(e.c_str());
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double writes = static_cast<double>(state.iterations()) * static_cast<double>(n);
  if (writes == 0) return;
  const double delivered = writes * static_cast<double>(frames);
  state.counters["per_member_us"] = 1e6 * wall / writes;
  if (frames > 1) state.counters["per_frame_us"] = 1e6 * wall / delivered;
  state.counters["sender_cpu_us"] = 1e6 * (thread_cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - writer_cpu0) / writes;
  state.counters["receiver_cpu_us"] = 1e6 * (readers.cpu_seconds() - reader_cpu0) / writes;
  state.counters["frames_per_wake"] = delivered / static_cast<double>(readers.wakeups() - wakeups0);
  state.SetItemsProcessed(static_cast<std::int64_t>(delivered));
}

// Args: members N, reader threads, edge-triggered (0/1), pinned (0/1).
void BM_FanOutOneFrame(benchmark::State& state) {
  run_fan_out(state, static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0, 1,
              state.range(3) != 0);
}
BENCHMARK(BM_FanOutOneFrame)
    ->ArgNames({"members", "readers", "edge", "pinned"})
    ->Args({1, 1, 0, 0})
    ->Args({10, 1, 0, 0})
    ->Args({100, 1, 0, 0})
    ->Args({1000, 1, 0, 0})
    ->Args({10, 2, 0, 0})
    ->Args({100, 2, 0, 0})
    ->Args({1000, 2, 0, 0})
    ->Args({1000, 1, 1, 0})
    ->Args({1000, 2, 1, 0})
    ->Args({1, 1, 0, 1})
    ->Args({1000, 1, 0, 1})
    ->Args({1000, 1, 1, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Args: members N, frames K per write (one reader thread, level-triggered).
void BM_FanOutBatched(benchmark::State& state) {
  run_fan_out(state, static_cast<std::size_t>(state.range(0)), 1, false, static_cast<std::size_t>(state.range(1)));
}
BENCHMARK(BM_FanOutBatched)
    ->ArgNames({"members", "frames"})
    ->ArgsProduct({{1, 10, 100, 1000}, {1, 8, 32}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Reads every receiver until `expected` bytes (cumulative) have arrived.
std::string drain(std::span<const Fd> receivers, std::uint64_t expected, std::uint64_t* received) {
  char buffer[64 * 1024];
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (*received < expected) {
    for (const Fd& fd : receivers) {
      const ssize_t got = ::recv(fd.get(), buffer, sizeof buffer, 0);
      if (got > 0) *received += static_cast<std::uint64_t>(got);
      else if (got == 0) return "recv: peer closed";
      else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return errno_text("recv");
    }
    if (std::chrono::steady_clock::now() > deadline)
      return "drain timed out: " + std::to_string(*received) + " of " + std::to_string(expected) + " bytes";
  }
  return {};
}

// The sender's cost alone: the same writes with no reader waiting in epoll
// (so no wake-up), the receivers drained after each iteration outside the
// timed region (manual time = the writes' wall time).
void BM_WriteOnly(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Pairs pairs;
  if (auto e = pairs.open(n); !e.empty()) return state.SkipWithError(e.c_str());
  char frame[kFrameBytes];
  std::memset(frame, 0x5a, sizeof frame);
  std::uint64_t written = 0, received = 0;
  auto round = [&](double* wall, double* cpu) -> std::string {
    const double cpu0 = thread_cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
    const auto wall0 = std::chrono::steady_clock::now();
    if (auto e = write_all(pairs.senders, frame, sizeof frame); !e.empty()) return e;
    *wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    *cpu = thread_cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - cpu0;
    written += sizeof frame * n;
    return drain(pairs.receivers, written, &received);
  };
  double wall = 0, cpu = 0, wall_sum = 0, cpu_sum = 0;
  for (int i = 0; i < kWarmupRounds; ++i)
    if (auto e = round(&wall, &cpu); !e.empty()) return state.SkipWithError(e.c_str());
  for (auto _ : state) {
    if (auto e = round(&wall, &cpu); !e.empty()) {
      state.SkipWithError(e.c_str());
      break;
    }
    state.SetIterationTime(wall);
    wall_sum += wall;
    cpu_sum += cpu;
  }
  const double writes = static_cast<double>(state.iterations()) * static_cast<double>(n);
  if (writes == 0) return;
  state.counters["per_member_us"] = 1e6 * wall_sum / writes;
  state.counters["sender_cpu_us"] = 1e6 * cpu_sum / writes;
}
BENCHMARK(BM_WriteOnly)->ArgName("members")->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->UseManualTime()->Unit(
    benchmark::kMicrosecond);

}  // namespace
