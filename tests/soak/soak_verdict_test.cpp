// The soak's verdict rules (deploy/soak.sh --help, "Fails"): baseline window, end, bounds per
// kind, warm-up, open files, the page's heap and listeners, the lines' exact text.
#include "soak_verdict.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

namespace fdi::soak {
namespace {

// Samples of one process every 10 s from 0 to end_s, RSS from rss_kib(t), 10 files (+extra_fds
// from fds_from_s on).
void AddSeries(std::vector<ProcessSample>* samples, const std::string& process, double end_s,
               double (*rss_kib)(double), double extra_fds = 0, double fds_from_s = 1e9) {
  for (double t = 0; t <= end_s; t += 10) {
    ProcessSample s;
    s.time_s = t;
    s.process = process;
    s.rss_kib = rss_kib(t);
    if (t > 0) s.cpu_pct = 2.0;
    s.fds = 10 + (t >= fds_from_s ? extra_fds : 0);
    s.db_bytes = 1000 + 10 * t;
    samples->push_back(s);
  }
}

double Flat(double) { return 100 * 1024; }
// +30 MiB from 100 s on (the last 3 samples of a 120 s run).
double GrowsLate(double t) { return (100 + (t >= 100 ? 30 : 0)) * 1024; }
// A start-up peak before the baseline window (W = 30 s in a 120 s run), flat afterwards.
double StartUpPeak(double t) { return (t < 30 ? 500 : 100) * 1024; }

VerdictOptions DefaultOptions() {
  VerdictOptions o;
  o.rss_bound_mib = {{"vehicle_agent", "8"}, {"rsu_monitor", "24"}, {"host_console", "24"},
                     {"chromium", "128"},    {"soak_page", "32"},   {"page_heap", "32"}};
  o.warm_up_s = {{"chromium", 360}};
  return o;
}

bool HasLine(const Verdict& v, const std::string& line) {
  return std::find(v.lines.begin(), v.lines.end(), line) != v.lines.end();
}

int CountPrefix(const Verdict& v, const std::string& prefix) {
  return static_cast<int>(std::count_if(v.lines.begin(), v.lines.end(),
                                        [&](const auto& l) { return l.rfind(prefix, 0) == 0; }));
}

std::string Joined(const Verdict& v) {
  std::string all;
  for (const auto& l : v.lines) all += l + "\n";
  return all;
}

TEST(SoakVerdict, KindDropsTheInstanceNumber) {
  EXPECT_EQ(KindOf("vehicle_agent_19"), "vehicle_agent");
  EXPECT_EQ(KindOf("rsu_monitor"), "rsu_monitor");
  EXPECT_EQ(KindOf("a_1_2"), "a_1");
}

TEST(SoakVerdict, ParsesTheCsvAfterItsHeader) {
  std::istringstream in(
      "time_s,process,rss_kib,cpu_pct,fds,threads,db_bytes\n"
      "0,rsu_monitor,2048,,12,9,4096\n\n"
      "10,rsu_monitor,3072,1.5,13,9,8192\n");
  const auto rows = ParseSoakCsv(in);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].process, "rsu_monitor");
  EXPECT_FALSE(rows[0].cpu_pct.has_value());
  EXPECT_DOUBLE_EQ(*rows[1].cpu_pct, 1.5);
  EXPECT_DOUBLE_EQ(rows[1].rss_kib, 3072);
  EXPECT_DOUBLE_EQ(rows[1].fds, 13);
  EXPECT_DOUBLE_EQ(rows[1].db_bytes, 8192);
  std::istringstream page(
      "time_s,page_heap_kib,js_heap_kib,dom_heap_kib,backing_store_kib,dom_nodes,event_listeners,"
      "documents\n40,5000,3000,1000,0,700,90,1\n");
  const auto page_rows = ParsePageCsv(page);
  ASSERT_EQ(page_rows.size(), 1u);
  EXPECT_DOUBLE_EQ(page_rows[0].page_heap_kib, 5000);
  EXPECT_DOUBLE_EQ(page_rows[0].dom_nodes, 700);
  EXPECT_DOUBLE_EQ(page_rows[0].event_listeners, 90);
}

TEST(SoakVerdict, NoSamplesFails) {
  const auto v = Judge({}, std::nullopt, DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_EQ(v.lines, std::vector<std::string>{"soak: FAIL no samples in the CSV"});
}

TEST(SoakVerdict, FlatRunPassesWithItsTable) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "rsu_monitor", 120, Flat);
  AddSeries(&s, "vehicle_agent_0", 120, Flat);
  const auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_TRUE(v.pass) << Joined(v);
  ASSERT_EQ(v.lines.size(), 4u) << Joined(v);
  EXPECT_EQ(
      v.lines[0],
      "process              base_MiB    end_MiB    growth   bound  fds_base   fds_end   cpu_%");
  EXPECT_EQ(
      v.lines[1],
      "rsu_monitor             100.0      100.0      +0.0      24        10        10     2.0");
  EXPECT_EQ(
      v.lines[2],
      "vehicle_agent_0         100.0      100.0      +0.0       8        10        10     2.0");
  // The history from the first sample at W = 30 s to the end: 1300 -> 2200 bytes over 90 s.
  EXPECT_EQ(v.lines[3],
            "history (alarms.sqlite + -wal): 1300 bytes at 30 s, 2200 at 120 s: +600 bytes/min");
}

TEST(SoakVerdict, GrowthBeyondItsKindsBoundFails) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "host_console", 120, GrowsLate);
  AddSeries(&s, "vehicle_agent_3", 120, Flat);
  const auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(HasLine(v,
                      "soak: FAIL host_console: RSS grew 30.0 MiB (baseline 100.0 MiB, median over "
                      "30-60 s; end 130.0 MiB, median of the last 3 samples) > bound 24 MiB for "
                      "host_console"))
      << Joined(v);
  EXPECT_EQ(CountPrefix(v, "soak: FAIL"), 1);
  // The FAIL lines come last, after the table and the history.
  EXPECT_EQ(v.lines.back().rfind("soak: FAIL host_console", 0), 0u);
}

TEST(SoakVerdict, GrowthEqualToTheBoundPassesAndZeroFailsAnyGrowth) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "host_console", 120, GrowsLate);
  auto options = DefaultOptions();
  options.rss_bound_mib["host_console"] = "30";
  EXPECT_TRUE(Judge(s, std::nullopt, options).pass);
  options.rss_bound_mib["host_console"] = "29.9";
  EXPECT_FALSE(Judge(s, std::nullopt, options).pass);
  std::vector<ProcessSample> flat;
  AddSeries(&flat, "host_console", 120, Flat);
  options.rss_bound_mib["host_console"] = "0";
  EXPECT_TRUE(Judge(flat, std::nullopt, options).pass);
  flat.back().rss_kib += 1024;  // one sample of the last 3 grown: their median is not
  EXPECT_TRUE(Judge(flat, std::nullopt, options).pass);
  flat[flat.size() - 2].rss_kib += 1024;
  EXPECT_FALSE(Judge(flat, std::nullopt, options).pass);
}

TEST(SoakVerdict, StartUpBeforeTheBaselineWindowIsNotCounted) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "rsu_monitor", 120, StartUpPeak);
  const auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_TRUE(v.pass) << Joined(v);
}

TEST(SoakVerdict, KindWithoutABoundIsReportedNotJudged) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "mystery", 120, GrowsLate);
  const auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_TRUE(v.pass);
  EXPECT_TRUE(HasLine(v,
                      "mystery                 100.0      130.0     +30.0                10 "
                      "       10     2.0"))
      << Joined(v);
}

TEST(SoakVerdict, ChromiumIsNotJudgedBeforeItsWarmUpEnds) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "chromium", 120, GrowsLate);
  const auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_TRUE(v.pass);
  EXPECT_TRUE(HasLine(v,
                      "chromium                    -      130.0         -     128         -   "
                      "     10     2.0"))
      << Joined(v);
  EXPECT_TRUE(HasLine(v,
                      "soak: note chromium: RSS growth not judged: its baseline is the median over "
                      "360-390 s (it warms up for 360 s) and this run ends at 120 s"));
}

TEST(SoakVerdict, ChromiumIsJudgedFromItsWarmUpInALongRun) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "chromium", 600, [](double t) { return (t >= 570 ? 400.0 : 100.0) * 1024; });
  const auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(HasLine(v,
                      "soak: FAIL chromium: RSS grew 300.0 MiB (baseline 100.0 MiB, median over "
                      "360-420 s; end 400.0 MiB, median of the last 3 samples) > bound 128 MiB for "
                      "chromium"))
      << Joined(v);
  EXPECT_EQ(CountPrefix(v, "soak: note"), 0);
}

TEST(SoakVerdict, OpenFilesBeyondTheirBoundFail) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "vehicle_agent_3", 120, Flat, 17, 100);
  auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(HasLine(v, "soak: FAIL vehicle_agent_3: open files grew from 10 to 27 (> 16 more)"))
      << Joined(v);
  std::vector<ProcessSample> sixteen;
  AddSeries(&sixteen, "vehicle_agent_3", 120, Flat, 16, 100);
  EXPECT_TRUE(Judge(sixteen, std::nullopt, DefaultOptions()).pass);
}

TEST(SoakVerdict, TooFewSamplesForABaselineFail) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "rsu_monitor", 120, Flat);
  AddSeries(&s, "host_console", 20, Flat);  // 3 samples, none in [30, 60)
  const auto v = Judge(s, std::nullopt, DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(
      HasLine(v, "soak: FAIL host_console: too few samples (3) for a baseline over 30-60 s"))
      << Joined(v);
}

std::vector<PageSample> Page(double end_s, double heap_growth_kib, double listener_growth,
                             double from_s = 0) {
  std::vector<PageSample> rows;
  for (double t = from_s; t <= end_s; t += 10) {
    const bool late = t >= 100;
    rows.push_back(
        {t, 5000 + (late ? heap_growth_kib : 0), 700, 90 + (late ? listener_growth : 0)});
  }
  return rows;
}

TEST(SoakVerdict, PageHeapAndListenersAreJudged) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "soak_page", 120, Flat);
  auto v = Judge(s, Page(120, 0, 0), DefaultOptions());
  EXPECT_TRUE(v.pass) << Joined(v);
  EXPECT_TRUE(HasLine(v,
                      "page_heap                 4.9        4.9      +0.0      32   (after a "
                      "full GC; DOM nodes 700 -> 700, event listeners 90 -> 90)"))
      << Joined(v);
  v = Judge(s, Page(120, 40 * 1024, 0), DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(HasLine(v,
                      "soak: FAIL page_heap: the page's live heap grew 40.0 MiB (baseline 4.9 MiB, "
                      "median over 30-60 s; end 44.9 MiB, median of the last 3 samples) > bound "
                      "32 MiB"))
      << Joined(v);
  v = Judge(s, Page(120, 0, 65), DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(HasLine(v, "soak: FAIL page: event listeners grew from 90 to 155 (> 64 more)"));
  EXPECT_TRUE(Judge(s, Page(120, 0, 64), DefaultOptions()).pass);
}

TEST(SoakVerdict, SlowPageDriverTakesItsFirstSampleAfterTheWindow) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "soak_page", 120, Flat);
  auto rows = Page(120, 40 * 1024, 0, 70);  // 70..120 s: none in [30, 60)
  const auto v = Judge(s, rows, DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_NE(Joined(v).find("(baseline 4.9 MiB, median over 70 s;"), std::string::npos) << Joined(v);
}

TEST(SoakVerdict, PageWithoutSamplesFails) {
  std::vector<ProcessSample> s;
  AddSeries(&s, "soak_page", 120, Flat);
  const auto v = Judge(s, std::vector<PageSample>{}, DefaultOptions());
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(HasLine(
      v,
      "soak: FAIL page: too few samples of the page (0) for a baseline from 30 s and 3 after it"));
}

}  // namespace
}  // namespace fdi::soak
