// The shipped executables as real processes on loopback: interpose-server on
// the embedded default database, two interpose-client processes (one records
// the room to BVH), their summaries and the recorded files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "cli_runner.h"
#include "interpose/bvh/raw.h"

namespace interpose::testing {
namespace {

using ::testing::HasSubstr;

// The integer after `key` in the first line holding `marker` (0: none).
// (No std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.)
int number_after(const std::string& text, const std::string& marker, const std::string& key) {
  const std::size_t line = text.find(marker);
  if (line == std::string::npos) return 0;
  const std::size_t at = text.find(key, line);
  if (at == std::string::npos || at > text.find('\n', line)) return 0;
  return std::atoi(text.c_str() + at + key.size());
}

const std::string kServer = INTERPOSE_SERVER_PATH;
const std::string kClient = INTERPOSE_CLIENT_PATH;

// interpose-server in the background on an ephemeral port; stopped (SIGINT) on destruction.
class ServerProcess {
 public:
  explicit ServerProcess(const std::filesystem::path& dir) : log_(dir / "server.log") {
    const CommandResult started = run_command(kServer + " --address 127.0.0.1 --port 0 --stats-ms 0 --log-level info > " +
                                              log_.string() + " 2>&1 & echo $!");
    pid_ = std::stoi(started.output);
    // It builds the database, then listens: bounded wait for the port in its log.
    for (int i = 0; i < 300 && port_ == 0; ++i) {
      port_ = number_after(slurp(log_), "event=listening", "port=");
      if (port_ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  ~ServerProcess() {
    if (pid_ > 0) kill(pid_, SIGINT);
  }
  int port() const { return port_; }
  std::string log() const { return slurp(log_); }

 private:
  std::filesystem::path log_;
  int pid_ = 0;
  int port_ = 0;
};

TEST(Executables, ClientsSynthesizeEveryAvatarAgreeAndRecordTheRoomToBvh) {
  const auto dir = fresh_dir("interpose_executables_test");
  ServerProcess server(dir);
  ASSERT_GT(server.port(), 0) << server.log();
  const std::string common = kClient + " --port " + std::to_string(server.port()) +
                             " --room e2e --duration-s 4 --change-s 0.7 --fps 30 --checksum-s 0.5";
  // Two clients at once: the walker in the background, the mixed one recording.
  const std::string walker_out = (dir / "walker.txt").string();
  run_command(common + " --name walker --scenario walk --cache-dir " + (dir / "cache-walk").string() + " > " +
              walker_out + " 2>&1 & echo $! > " + (dir / "walker.pid").string());
  const CommandResult mixed = run_command(common + " --name mixed --scenario mixed --seed 5 --cache-dir " +
                                          (dir / "cache-mixed").string() + " --record " + (dir / "rec").string());
  // The walker started first and runs as long: wait (bounded) for its summary.
  std::string walker;
  for (int i = 0; i < 200 && walker.find("pose checksums") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    walker = slurp(walker_out);
  }
  ASSERT_EQ(mixed.status, 0) << mixed.output << "\nserver:\n" << server.log();
  for (const std::string& out : {mixed.output, walker}) {
    EXPECT_THAT(out, HasSubstr("state joined"));
    EXPECT_THAT(out, HasSubstr(", failed 0"));
    EXPECT_THAT(out, HasSubstr("mismatched 0"));
    EXPECT_THAT(out, HasSubstr("errors 0"));
    EXPECT_GT(number_after(out, "pose checksums", "matched "), 0) << out;  // the other client's avatar was verified
  }
  EXPECT_THAT(mixed.output, HasSubstr("recorded 2 avatars"));

  // One BVH per avatar, ~30 Hz over the run, parseable by our own importer.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "rec")) {
    ++files;
    bvh::ParseError error;
    const auto clip = bvh::load(entry.path(), &error);
    ASSERT_TRUE(clip) << entry.path() << ": " << error.message;
    EXPECT_NEAR(clip->frame_time, 1.0 / 30.0, 1e-6);
    EXPECT_GT(clip->frame_count, 30u) << entry.path();   // more than a second of the 4 s run
    EXPECT_LE(clip->frame_count, 4u * 30u + 2u) << entry.path();
    EXPECT_EQ(clip->joints.size(), 6u);  // the tracker figure
  }
  EXPECT_EQ(files, 2u);
}

}  // namespace
}  // namespace interpose::testing
