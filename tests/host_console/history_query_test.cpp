// Which rows a history read selects (services/host_console/history_query.hpp): the query made
// from the text options of `host_console history` and of the web API's /api/history, its one
// limit rule (1..kMaxHistoryRows, the CLI naming none), and AlarmStore::History running it.
#include "history_query.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "alarm_store.hpp"
#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

// What MakeHistoryQuery refuses `limit` with.
std::string LimitError(const std::string& limit) {
  try {
    MakeHistoryQuery(std::nullopt, std::nullopt, std::nullopt, limit);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(taken)";
}

TEST(HistoryQuery, NoOptionsSelectEveryRowWithNoLimit) {
  const HistoryQuery q = MakeHistoryQuery(std::nullopt, std::nullopt, std::nullopt, std::nullopt);
  EXPECT_FALSE(q.since_unix_ms);
  EXPECT_FALSE(q.until_unix_ms);
  EXPECT_TRUE(q.levels.empty());
  EXPECT_FALSE(q.limit) << "host_console history prints every row";
  EXPECT_FALSE(q.newest_first);
}

TEST(HistoryQuery, LevelsAreCommaSeparatedNames) {
  const HistoryQuery q = MakeHistoryQuery(std::nullopt, std::nullopt,
                                          std::string("data,,system,communication"), std::nullopt);
  EXPECT_EQ(q.levels, (std::vector<msg::AlarmLevel>{msg::LEVEL_DATA, msg::LEVEL_SYSTEM,
                                                    msg::LEVEL_COMMUNICATION}));
  try {
    MakeHistoryQuery(std::nullopt, std::nullopt, std::string("system,bogus"), std::nullopt);
    FAIL() << "level bogus was taken";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "level 'bogus': expected system, component, communication or data");
  }
}

TEST(HistoryQuery, UntilBeforeSinceIsRefused) {
  EXPECT_THROW(MakeHistoryQuery(std::string("10"), std::string("5"), std::nullopt, std::nullopt),
               InvalidArgument);
  const HistoryQuery same =
      MakeHistoryQuery(std::string("10"), std::string("10"), std::nullopt, std::nullopt);
  EXPECT_EQ(same.since_unix_ms, same.until_unix_ms);
}

// The one limit rule, the web API's: decimal digits in 1..500, the message saying how to get
// older rows.
TEST(HistoryQuery, TheLimitIsOneToTheMostRowsARead) {
  EXPECT_EQ(kMaxHistoryRows, 500);
  EXPECT_EQ(MakeHistoryQuery(std::nullopt, std::nullopt, std::nullopt, std::string("1")).limit, 1);
  EXPECT_EQ(MakeHistoryQuery(std::nullopt, std::nullopt, std::nullopt, std::string("500")).limit,
            500);
  EXPECT_EQ(LimitError("501"),
            "limit '501': expected an integer in 1..500 (at most 500 rows a request; for older "
            "rows ask again with until=)");
  for (const char* bad : {"0", "", "abc", "-1", "+5", " 5", "5 ", "1e2", "10000", "99999999999"}) {
    EXPECT_EQ(LimitError(bad).rfind(std::string("limit '") + bad +
                                        "': expected an integer in "
                                        "1..500",
                                    0),
              0u)
        << bad;
  }
  // A long value is cut in the message.
  EXPECT_EQ(LimitError(std::string(100, '9')).find(std::string(33, '9')), std::string::npos);
}

TEST(HistoryQuery, ABadLimitIsNamedBeforeABadTime) {
  try {
    MakeHistoryQuery(std::string("yesterday"), std::nullopt, std::nullopt, std::string("0"));
    FAIL() << "taken";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("limit '0'", 0), 0u) << e.what();
  }
}

msg::Alarm Change(const std::string& id, msg::AlarmLevel level, std::uint64_t seq) {
  msg::Alarm a;
  a.alarm_id(id);
  a.monitor_run("run1");
  a.seq(seq);
  a.level(level);
  a.event(msg::EVENT_ALARM_RAISED);
  a.state(msg::STATE_RAISED);
  a.vehicle(-1);
  a.value(std::nan(""));
  a.threshold(std::nan(""));
  a.onset_s(std::nan(""));
  a.t_s(static_cast<double>(seq));
  return a;
}

class HistoryQueryStore : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = ::testing::TempDir() + "/history_query_" + std::to_string(getpid()) + ".sqlite";
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((db_ + suffix).c_str());
    store_ = std::make_unique<AlarmStore>(db_);
    // Rows 1..4, received at 1000, 2000, 3000, 4000 ms.
    store_->Insert(Change("p0/system/r1", msg::LEVEL_SYSTEM, 1), 1000);
    store_->Insert(Change("p0/component/v1/gps", msg::LEVEL_COMPONENT, 1), 2000);
    store_->Insert(Change("p0/system/r1", msg::LEVEL_SYSTEM, 2), 3000);
    store_->Insert(Change("p0/communication/v2", msg::LEVEL_COMMUNICATION, 1), 4000);
  }
  void TearDown() override {
    store_.reset();
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((db_ + suffix).c_str());
  }
  std::vector<std::int64_t> RowsOf(const HistoryQuery& q) const {
    std::vector<std::int64_t> rows;
    for (const StoredChange& c : store_->History(q)) rows.push_back(c.row);
    return rows;
  }
  std::string db_;
  std::unique_ptr<AlarmStore> store_;
};

TEST_F(HistoryQueryStore, SelectsByTimeInclusiveAndByLevel) {
  using Rows = std::vector<std::int64_t>;
  EXPECT_EQ(RowsOf(MakeHistoryQuery(std::nullopt, std::nullopt, std::nullopt, std::nullopt)),
            (Rows{1, 2, 3, 4}));
  EXPECT_EQ(
      RowsOf(MakeHistoryQuery(std::string("2"), std::string("3"), std::nullopt, std::nullopt)),
      (Rows{2, 3}));
  EXPECT_EQ(RowsOf(MakeHistoryQuery(std::nullopt, std::nullopt, std::string("system,communication"),
                                    std::nullopt)),
            (Rows{1, 3, 4}));
  EXPECT_EQ(RowsOf(MakeHistoryQuery(std::string("2.5"), std::nullopt, std::string("system"),
                                    std::nullopt)),
            (Rows{3}));
}

TEST_F(HistoryQueryStore, TheLimitKeepsTheOldestOrWithNewestFirstTheNewest) {
  using Rows = std::vector<std::int64_t>;
  HistoryQuery q = MakeHistoryQuery(std::nullopt, std::nullopt, std::nullopt, std::string("2"));
  EXPECT_EQ(RowsOf(q), (Rows{1, 2}));
  q.newest_first = true;
  EXPECT_EQ(RowsOf(q), (Rows{4, 3}));
  q.limit.reset();
  EXPECT_EQ(RowsOf(q), (Rows{4, 3, 2, 1}));
}

}  // namespace
}  // namespace fdi::services
