// The console's loop (services/host_console/host_console_app.hpp) with DDS in process: alarm
// changes that arrive while another process holds the history locked for longer than the busy
// timeout are held and stored once it lets go (the console exited at the first
// alarm). A domain of its own, so that nothing else on the host is heard.
#include "host_console_app.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <string>
#include <thread>

#include "fdi/services/listeners.hpp"
#include "fdi/services/topics.hpp"

namespace fdi::services {
namespace {

using namespace std::chrono_literals;

constexpr int kDomain = 217;

msg::Alarm Change(std::uint64_t seq) {
  msg::Alarm a;
  a.alarm_id("p0/system/r1");
  a.monitor_run("run1");
  a.seq(seq);
  a.level(msg::LEVEL_SYSTEM);
  a.event(seq % 2 == 1 ? msg::EVENT_ALARM_RAISED : msg::EVENT_ALARM_CLEARED);
  a.state(seq % 2 == 1 ? msg::STATE_RAISED : msg::STATE_CLEARED);
  a.spacing(0);
  a.vehicle(-1);
  a.value(std::nan(""));
  a.threshold(std::nan(""));
  a.onset_s(std::nan(""));
  a.t_s(static_cast<double>(seq));
  a.message("change " + std::to_string(seq));
  return a;
}

TEST(HostConsoleApp, ChangesReceivedWhileTheHistoryIsLockedAreStoredAfterwards) {
  const std::string db =
      ::testing::TempDir() + "/console_lock_" + std::to_string(getpid()) + ".sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((db + suffix).c_str());
  HostConsoleConfig config;
  config.db = db;
  config.quiet = true;
  config.web = false;
  config.exit_after_s = 9.0;
  config.node.domain = kDomain;
  HostConsoleApp console(config);

  NodeConfig nc;
  nc.domain = kDomain;
  nc.name = "host_console_app_test";
  DdsNode node(nc);
  auto* writer = node.CreateWriter(node.topic<msg::AlarmPubSubType>(kAlarmTopic), AlarmWriterQos());

  // Another process's write transaction for 7 s: longer than the 5 s busy timeout.
  std::promise<void> locked;
  std::future<void> taken = locked.get_future();
  std::thread other([&db, locked = std::move(locked)]() mutable {
    SQLite::Database holder(db, SQLite::OPEN_READWRITE);
    holder.exec("BEGIN IMMEDIATE");
    locked.set_value();
    std::this_thread::sleep_for(7s);
    holder.exec("COMMIT");
  });
  taken.wait();
  std::future<int> run = std::async(std::launch::async, [&] { return console.Run(); });
  ASSERT_TRUE(WaitForMatch(writer, 1, 5s));
  for (std::uint64_t seq = 1; seq <= 6; ++seq) {
    msg::Alarm a = Change(seq);
    writer->write(&a);
  }
  other.join();
  EXPECT_EQ(run.get(), 0);  // it did not stop at the first alarm
  AlarmStore store(db, /*read_only=*/true);
  const auto rows = store.History({});
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].alarm.seq(), i + 1);
}

}  // namespace
}  // namespace fdi::services
