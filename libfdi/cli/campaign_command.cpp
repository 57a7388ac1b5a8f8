// fdi evaluate --campaign: a grid of runs, in parallel, one CSV row each (resumable), a
// summary per fault class from the rows.
#include "campaign_command.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vector>

#include "campaign_analysis.hpp"
#include "campaign_file.hpp"
#include "campaign_plots.hpp"
#include "campaign_report.hpp"
#include "campaign_row.hpp"
#include "campaign_runner.hpp"
#include "commands.hpp"
#include "fdi/common/error.hpp"

namespace fdi::cli {
namespace {

std::string Duration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

// `done` of `total` runs have rows, `ran` of them in this process over `elapsed_s` (the ETA's
// pace; a resumed campaign's earlier rows took no time here).
void CampaignProgress(int done, int total, int ran, double elapsed_s, bool final_line) {
  const bool tty = isatty(STDERR_FILENO) != 0;
  const double eta = ran > 0 ? elapsed_s / ran * (total - done) : -1.0;
  if (tty) {
    const int width = 30, filled = total > 0 ? width * done / total : width;
    std::fprintf(stderr, "\r[%s%s] %d/%d runs, %s elapsed, ETA %s   ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total, Duration(elapsed_s).c_str(), done < total ? Duration(eta).c_str() : "0s");
    if (final_line) std::fprintf(stderr, "\n");
  } else if (final_line || done % std::max(1, total / 10) == 0) {
    std::fprintf(stderr, "campaign: %d/%d runs, %s elapsed, ETA %s\n", done, total,
                 Duration(elapsed_s).c_str(), Duration(eta).c_str());
  }
}

}  // namespace

int RunCampaign(const CampaignOptions& o) {
  const Campaign campaign = LoadCampaign(o.file);
  const std::string rows_path = o.rows.empty() ? campaign.name + ".rows.csv" : o.rows;
  std::set<std::string> keys;
  for (const CampaignRun& r : campaign.runs) keys.insert(r.Key());
  std::set<std::string> done;
  std::error_code ec;
  const bool resume =
      std::filesystem::exists(rows_path, ec) && std::filesystem::file_size(rows_path, ec) > 0;
  if (resume) {
    for (const CampaignRow& r : ReadCampaignRows(rows_path)) done.insert(r.key);
    // A row cut short by an interruption (no newline): cut off, so that the next row starts a
    // line of its own; its run is run again.
    if (!o.report_only) {
      std::ifstream in(rows_path, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      if (!text.empty() && text.back() != '\n') {
        std::filesystem::resize_file(rows_path, text.rfind('\n') + 1);
        std::fprintf(stderr, "campaign: the last row of %s was cut short: run again\n",
                     rows_path.c_str());
      }
    }
  }
  std::vector<const CampaignRun*> todo;
  for (const CampaignRun& r : campaign.runs) {
    if (done.count(r.Key()) == 0) todo.push_back(&r);
  }
  const int total = static_cast<int>(campaign.runs.size());
  const int jobs =
      std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::fprintf(stderr, "campaign %s: %d runs%s; rows in %s%s\n", campaign.name.c_str(), total,
               campaign.skipped_combinations
                   ? (" (" + std::to_string(campaign.skipped_combinations) +
                      " combinations left out: the fault's vehicle is beyond the platoon)")
                         .c_str()
                   : "",
               rows_path.c_str(),
               resume ? (", " + std::to_string(total - static_cast<int>(todo.size())) +
                         " done before (resumed)")
                            .c_str()
                      : "");
  if (!o.report_only && !todo.empty()) {
    FILE* out = std::fopen(rows_path.c_str(), "a");
    if (out == nullptr) throw InvalidArgument(rows_path + ": cannot be written");
    if (!resume) std::fprintf(out, "%s\n", CampaignCsvHeader().c_str());
    std::fflush(out);
    std::mutex mutex;
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    int finished = total - static_cast<int>(todo.size()), ran = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const int goal = total;
    auto worker = [&] {
      for (std::size_t k; !failed && (k = next++) < todo.size();) {
        try {
          const CampaignRow row = RunCampaignRun(campaign, *todo[k]);
          std::lock_guard<std::mutex> lock(mutex);
          // One line a run, flushed: an interrupted campaign loses only the runs in flight.
          std::fprintf(out, "%s\n", CampaignCsvLine(row).c_str());
          std::fflush(out);
          ++finished;
          ++ran;
          CampaignProgress(
              finished, goal, ran,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              finished == goal);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!failed) error = std::current_exception();
          failed = true;
        }
      }
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < std::min<int>(jobs, static_cast<int>(todo.size())); ++j) {
      pool.emplace_back(worker);
    }
    for (std::thread& t : pool) t.join();
    std::fclose(out);
    if (error) std::rethrow_exception(error);
  }
  // The summary is made from the rows (of this campaign's runs), as a later analysis would.
  std::vector<CampaignRow> rows;
  if (std::filesystem::exists(rows_path, ec)) {
    for (CampaignRow& r : ReadCampaignRows(rows_path)) {
      if (keys.count(r.key)) rows.push_back(std::move(r));
    }
  }
  const std::vector<CampaignClassSummary> summary = SummarizeCampaign(rows);
  const std::vector<CampaignSensitivityPoint> sensitivity = CampaignSensitivity(rows);
  const std::vector<CampaignRocPoint> roc = CampaignRoc(rows);
  std::vector<std::string> pngs;
  if (!o.plots.empty()) pngs = WriteCampaignPlots(o.plots, roc, sensitivity);
  if (o.json) {
    nlohmann::ordered_json j;
    j["campaign"] = campaign.name;
    j["rows_file"] = rows_path;
    j["runs"] = total;
    j["rows"] = rows.size();
    j["ran"] = o.report_only ? 0 : static_cast<int>(todo.size());
    j["horizon_s"] = campaign.horizon_s;
    j["summary"] = nlohmann::ordered_json::array();
    for (const CampaignClassSummary& c : summary) {
      nlohmann::ordered_json e = SummaryJson(c);
      const double smallest =
          SmallestReliablyDetected(sensitivity, c.detector, c.threshold_scale, c.fault_class);
      e["smallest_size_detected_95"] =
          std::isfinite(smallest) ? nlohmann::json(smallest) : nlohmann::json(nullptr);
      j["summary"].push_back(e);
    }
    j["plots"] = pngs;
    j["roc"] = nlohmann::ordered_json::array();
    for (const CampaignRocPoint& p : roc) j["roc"].push_back(RocJson(p));
    j["sensitivity"] = nlohmann::ordered_json::array();
    for (const CampaignSensitivityPoint& p : sensitivity) {
      j["sensitivity"].push_back(SensitivityJson(p));
    }
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("campaign %s: %zu of %d runs in %s, horizon %.1f s\n", campaign.name.c_str(),
                rows.size(), total, rows_path.c_str(), campaign.horizon_s);
    PrintCampaignTable(summary);
    PrintSensitivity(summary, sensitivity);
    PrintRoc(roc);
    for (const std::string& png : pngs) std::printf("plot: %s\n", png.c_str());
  }
  return static_cast<int>(rows.size()) == total ? kExitOk : kExitFailure;
}

}  // namespace fdi::cli
