// fdi evaluate: Monte Carlo over seeds of one scenario, per detector.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "campaign_analysis.hpp"
#include "campaign_file.hpp"
#include "campaign_plots.hpp"
#include "campaign_row.hpp"
#include "campaign_runner.hpp"
#include "commands.hpp"
#include "evaluation.hpp"
#include "fdi/cli/option_checks.hpp"
#include "fdi/common/error.hpp"
#include "fdi/decision/residual_evaluator.hpp"

namespace fdi::cli {
namespace {

struct EvaluateOptions {
  std::string scenario;
  int seeds = 20;
  std::string detector = "adaptive";
  double horizon_s = 10.0;
  bool json = false;
  // A campaign (issue #15):
  std::string campaign;
  std::string rows;  ///< Default: <campaign name>.rows.csv in the current folder.
  int jobs = 0;      ///< 0: one per core.
  bool report_only = false;
  std::string plots;  ///< With --campaign: draw the ROC and sensitivity figures here.
};

void Progress(const std::string& detector, int done, int total) {
  const bool tty = isatty(STDERR_FILENO) != 0;
  const int width = 30, filled = width * done / total;
  if (tty) {
    std::fprintf(stderr, "\r%-8s [%s%s] %d/%d seeds", detector.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total);
    if (done == total) std::fprintf(stderr, "\n");
  } else if (done == total || done % std::max(1, total / 10) == 0) {
    std::fprintf(stderr, "%s: %d/%d seeds\n", detector.c_str(), done, total);
  }
}

// A figure, or null where it is NaN or infinite (an empty percentile).
nlohmann::json Figure(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// `name`_p50_s and `name`_p95_s of `delays` (nearest rank; null when empty).
void AddDelayPercentiles(nlohmann::ordered_json* j, const std::string& name,
                         const std::vector<double>& delays) {
  (*j)[name + "_p50_s"] = Figure(EvaluationMetrics::DelayPercentile(delays, 50));
  (*j)[name + "_p95_s"] = Figure(EvaluationMetrics::DelayPercentile(delays, 95));
}

nlohmann::ordered_json ToJson(const EvaluationMetrics& m) {
  const auto number = Figure;
  nlohmann::ordered_json j;
  j["detector"] = m.detector;
  j["seeds"] = m.seeds;
  j["faults"] = m.faults;
  j["false_alarms"] = m.false_alarms;
  j["fault_free_hours"] = m.fault_free_hours;
  j["false_alarms_per_hour"] = m.false_alarms_per_hour();
  j["missed_detections"] = m.missed;
  j["detection_delay_median_s"] = number(m.DelayPercentile(m.detection_delays_s, 50));
  j["detection_delay_p95_s"] = number(m.DelayPercentile(m.detection_delays_s, 95));
  j["isolation_accuracy"] = m.isolation_accuracy();
  j["isolation_delay_median_s"] = number(m.DelayPercentile(m.isolation_delays_s, 50));
  j["isolation_delay_p95_s"] = number(m.DelayPercentile(m.isolation_delays_s, 95));
  j["isolation_after_alarm_median_s"] = number(m.DelayPercentile(m.after_alarm_delays_s, 50));
  j["isolation_after_alarm_p95_s"] = number(m.DelayPercentile(m.after_alarm_delays_s, 95));
  j["corrections"] = m.corrections;
  j["confusion"] = nlohmann::ordered_json::object();
  for (const auto& [row, cells] : m.confusion) j["confusion"][row] = cells;
  return j;
}

void PrintTable(const std::string& scenario, const std::vector<EvaluationMetrics>& all) {
  std::printf("scenario %s, %d seeds\n", scenario.c_str(), all.front().seeds);
  std::printf("%-9s %8s %10s %7s %10s %10s %9s %10s %10s %10s %10s %6s\n", "detector", "FA/hour",
              "false al.", "missed", "detect p50", "detect p95", "isolated", "isol. p50",
              "isol. p95", "alarm→p50", "alarm→p95", "corr.");
  auto seconds = [](double s) {
    char buf[32];
    if (std::isfinite(s))
      std::snprintf(buf, sizeof buf, "%.2fs", s);
    else
      std::snprintf(buf, sizeof buf, "-");
    return std::string(buf);
  };
  for (const EvaluationMetrics& m : all) {
    std::printf("%-9s %8.1f %10d %4d/%-2d %10s %10s %4d/%-4d %10s %10s %10s %10s %6d\n",
                m.detector.c_str(), m.false_alarms_per_hour(), m.false_alarms, m.missed, m.faults,
                seconds(m.DelayPercentile(m.detection_delays_s, 50)).c_str(),
                seconds(m.DelayPercentile(m.detection_delays_s, 95)).c_str(), m.correctly_isolated,
                m.faults, seconds(m.DelayPercentile(m.isolation_delays_s, 50)).c_str(),
                seconds(m.DelayPercentile(m.isolation_delays_s, 95)).c_str(),
                seconds(m.DelayPercentile(m.after_alarm_delays_s, 50)).c_str(),
                seconds(m.DelayPercentile(m.after_alarm_delays_s, 95)).c_str(), m.corrections);
  }
  for (const EvaluationMetrics& m : all) {
    std::printf("\nconfusion (%s): true → diagnosed [count]\n", m.detector.c_str());
    if (m.confusion.empty()) std::printf("  (no faults, no diagnoses)\n");
    for (const auto& [row, cells] : m.confusion) {
      for (const auto& [col, count] : cells) {
        std::printf("  %-26s → %-26s %d\n", row.c_str(), col.c_str(), count);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Campaigns: a grid of runs, in parallel, one CSV row each (resumable), a summary per fault
// class from the rows.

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

// "adaptive", or "adaptive x2" for a threshold scale other than 1.
std::string DetectorLabel(const std::string& detector, double threshold_scale) {
  if (threshold_scale == 1.0) return detector;
  char buf[32];
  std::snprintf(buf, sizeof buf, " x%g", threshold_scale);
  return detector + buf;
}

nlohmann::ordered_json SummaryJson(const CampaignClassSummary& c) {
  const auto number = Figure;
  nlohmann::ordered_json j;
  j["detector"] = c.detector;
  j["threshold_scale"] = c.threshold_scale;
  j["fault_class"] = c.fault_class;
  j["runs"] = c.runs;
  j["missed"] = c.missed;
  j["missed_rate"] = number(c.missed_rate());
  j["false_alarms"] = c.false_alarms;
  j["fault_free_hours"] = c.fault_free_hours;
  j["false_alarms_per_hour"] = number(c.false_alarms_per_hour());
  AddDelayPercentiles(&j, "detection_delay", c.detection_delays_s);
  AddDelayPercentiles(&j, "isolation_delay", c.isolation_delays_s);
  j["correct"] = c.correct;
  j["wrong_vehicle"] = c.wrong_vehicle;
  j["wrong_component"] = c.wrong_component;
  j["undiagnosed"] = c.undiagnosed;
  j["confusion"] = nlohmann::ordered_json::object();
  for (const auto& [row, cells] : c.confusion) j["confusion"][row] = cells;
  return j;
}

void PrintCampaignTable(const std::vector<CampaignClassSummary>& all) {
  auto seconds = [](double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, std::isfinite(s) ? "%.2fs" : "-", s);
    return std::string(buf);
  };
  std::printf("%-12s %-26s %5s %7s %8s %9s %9s %9s %9s %7s %7s %7s %5s\n", "detector",
              "fault class", "runs", "missed", "FA/hour", "det. p50", "det. p95", "isol. p50",
              "isol. p95", "correct", "wrong v", "wrong c", "none");
  for (const CampaignClassSummary& c : all) {
    char missed[16];
    std::snprintf(missed, sizeof missed, std::isfinite(c.missed_rate()) ? "%.0f%%" : "-",
                  100.0 * c.missed_rate());
    std::printf("%-12s %-26s %5d %7s %8.1f %9s %9s %9s %9s %7d %7d %7d %5d\n",
                DetectorLabel(c.detector, c.threshold_scale).c_str(), c.fault_class.c_str(), c.runs,
                missed, c.false_alarms_per_hour(),
                seconds(EvaluationMetrics::DelayPercentile(c.detection_delays_s, 50)).c_str(),
                seconds(EvaluationMetrics::DelayPercentile(c.detection_delays_s, 95)).c_str(),
                seconds(EvaluationMetrics::DelayPercentile(c.isolation_delays_s, 50)).c_str(),
                seconds(EvaluationMetrics::DelayPercentile(c.isolation_delays_s, 95)).c_str(),
                c.correct, c.wrong_vehicle, c.wrong_component, c.undiagnosed);
  }
  for (const CampaignClassSummary& c : all) {
    if (c.confusion.empty()) continue;
    std::printf("\nconfusion (%s, %s): true → diagnosed [count]\n",
                DetectorLabel(c.detector, c.threshold_scale).c_str(), c.fault_class.c_str());
    for (const auto& [row, cells] : c.confusion) {
      for (const auto& [col, count] : cells) {
        std::printf("  %-26s → %-26s %d\n", row.c_str(), col.c_str(), count);
      }
    }
  }
}

nlohmann::ordered_json SensitivityJson(const CampaignSensitivityPoint& p) {
  const auto number = Figure;
  nlohmann::ordered_json j;
  j["detector"] = p.detector;
  j["threshold_scale"] = p.threshold_scale;
  j["fault_class"] = p.fault_class;
  j["magnitude"] = number(p.magnitude);
  j["size"] = number(p.size());
  j["runs"] = p.runs;
  j["detected"] = p.detected;
  j["correct"] = p.correct;
  AddDelayPercentiles(&j, "detection_delay", p.detection_delays_s);
  AddDelayPercentiles(&j, "isolation_delay", p.isolation_delays_s);
  return j;
}

// Per detector and fault class: each magnitude's detected and correctly isolated share and
// detection delay, and the smallest size detected in ≥ 95 % of the runs (issue #15).
void PrintSensitivity(const std::vector<CampaignClassSummary>& classes,
                      const std::vector<CampaignSensitivityPoint>& points) {
  std::printf(
      "\nsensitivity: magnitude: detected %% / correctly isolated %% / detection delay p50\n");
  for (const CampaignClassSummary& c : classes) {
    if (c.fault_class == "none") continue;
    const double smallest =
        SmallestReliablyDetected(points, c.detector, c.threshold_scale, c.fault_class);
    // A stuck reading or a dropout has no size: "none" would read as "never detected".
    bool sized = false;
    for (const CampaignSensitivityPoint& p : points) {
      sized = sized || (p.detector == c.detector && p.threshold_scale == c.threshold_scale &&
                        p.fault_class == c.fault_class && !std::isnan(p.magnitude));
    }
    char head[160];
    std::snprintf(head, sizeof head,
                  !sized                    ? "- (a fault without a size)"
                  : std::isfinite(smallest) ? "%.4g"
                                            : "none",
                  smallest);
    std::printf("%-12s %-26s smallest size detected in >= 95 %% of runs: %s\n",
                DetectorLabel(c.detector, c.threshold_scale).c_str(), c.fault_class.c_str(), head);
    for (const CampaignSensitivityPoint& p : points) {
      if (p.detector != c.detector || p.threshold_scale != c.threshold_scale ||
          p.fault_class != c.fault_class) {
        continue;
      }
      const double d = EvaluationMetrics::DelayPercentile(p.detection_delays_s, 50);
      char m[32], delay[32];
      std::snprintf(m, sizeof m, std::isnan(p.magnitude) ? "-" : "%.4g", p.magnitude);
      std::snprintf(delay, sizeof delay, std::isfinite(d) ? "%.2fs" : "-", d);
      std::printf("    %8s: %3.0f%% / %3.0f%% / %s (%d runs)\n", m, 100 * p.detected_rate(),
                  100 * p.correct_rate(), delay, p.runs);
    }
  }
}

nlohmann::ordered_json RocJson(const CampaignRocPoint& p) {
  const auto number = Figure;
  nlohmann::ordered_json j;
  j["detector"] = p.detector;
  j["threshold_scale"] = p.threshold_scale;
  j["false_alarms"] = p.false_alarms;
  j["fault_free_hours"] = p.fault_free_hours;
  j["false_alarms_per_hour"] = number(p.false_alarms_per_hour());
  j["faulty_runs"] = p.faulty_runs;
  j["missed"] = p.missed;
  j["missed_rate"] = number(p.missed_rate());
  AddDelayPercentiles(&j, "detection_delay", p.detection_delays_s);
  return j;
}

// One line per detector and threshold scale: false alarms per hour against missed detections
// and detection delay (issue #15: the detectors compared at equal false-alarm rates).
void PrintRoc(const std::vector<CampaignRocPoint>& roc) {
  std::printf("\nROC: operating points (threshold scale) over every run\n");
  std::printf("%-9s %6s %9s %7s %9s %9s %6s\n", "detector", "scale", "FA/hour", "missed",
              "det. p50", "det. p95", "runs");
  for (const CampaignRocPoint& p : roc) {
    char missed[16], d50[16], d95[16];
    std::snprintf(missed, sizeof missed, std::isfinite(p.missed_rate()) ? "%.1f%%" : "-",
                  100.0 * p.missed_rate());
    const double a = EvaluationMetrics::DelayPercentile(p.detection_delays_s, 50);
    const double b = EvaluationMetrics::DelayPercentile(p.detection_delays_s, 95);
    std::snprintf(d50, sizeof d50, std::isfinite(a) ? "%.2fs" : "-", a);
    std::snprintf(d95, sizeof d95, std::isfinite(b) ? "%.2fs" : "-", b);
    std::printf("%-9s %6g %9.1f %7s %9s %9s %6d\n", p.detector.c_str(), p.threshold_scale,
                p.false_alarms_per_hour(), missed, d50, d95, p.faulty_runs);
  }
}

int RunCampaign(const EvaluateOptions& o) {
  const Campaign campaign = LoadCampaign(o.campaign);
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

// --detector: one of the detectors, or all of them.
std::vector<std::string> DetectorChoices() {
  std::vector<std::string> choices = decision::DetectorNames();
  choices.emplace_back("all");
  return choices;
}

int RunEvaluate(const EvaluateOptions& o) {
  if (!o.campaign.empty()) return RunCampaign(o);
  std::vector<std::string> detectors;
  if (o.detector == "all")
    detectors = decision::DetectorNames();
  else
    detectors = {o.detector};
  // Seeds 1..N (the scenario's own seed is replaced).
  std::vector<EvaluationMetrics> all;
  std::string name;
  for (const std::string& d : detectors) {
    EvaluationMetrics m;
    m.detector = d;
    for (int s = 1; s <= o.seeds; ++s) {
      DiagnosisSource source;
      source.scenario = o.scenario;
      source.seed = static_cast<std::uint64_t>(s);
      source.detector = *decision::ParseDetectorKind(d);
      const DiagnosisResult run = RunDiagnosis(source);
      name = run.name;
      ScoreRun(run, o.horizon_s, o.horizon_s, &m);
      Progress(d, s, o.seeds);
    }
    all.push_back(std::move(m));
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["scenario"] = name;
    j["seeds"] = o.seeds;
    j["horizon_s"] = o.horizon_s;
    j["results"] = nlohmann::ordered_json::array();
    for (const EvaluationMetrics& m : all) j["results"].push_back(ToJson(m));
    std::printf("%s\n", j.dump().c_str());
  } else {
    PrintTable(name, all);
  }
  return kExitOk;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, int* exit_code) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Monte Carlo over noise seeds 1..N of a scenario: false alarms per hour of fault-free "
      "time, missed detections, detection delay (median, p95), isolation accuracy and the "
      "confusion matrix of true vs diagnosed (vehicle, component). With --campaign, the same "
      "per fault class over a grid of runs.");
  CLI::Option* scenario =
      cmd->add_option("--scenario", o->scenario, "Scenario YAML")->check(CLI::ExistingFile);
  CLI::Option* seeds =
      cmd->add_option("--seeds", o->seeds, "Number of seeds (1..N)")->check(CLI::Range(1, 100000));
  CLI::Option* campaign =
      cmd->add_option("--campaign", o->campaign,
                      "A fault campaign (YAML, deploy/campaigns/): a grid of scenarios, platoon "
                      "sizes, detectors, faults and seeds, run in parallel, one CSV row per run "
                      "(--rows), resumed where it stopped, summarised per fault class")
          ->check(CLI::ExistingFile)
          ->excludes(scenario)
          ->excludes(seeds);
  cmd->add_option("--rows", o->rows,
                  "With --campaign: the CSV of the runs' rows (default <name>.rows.csv here); "
                  "the runs it has are not run again")
      ->needs(campaign);
  cmd->add_option("--jobs", o->jobs, "With --campaign: runs at once (default: one per core)")
      ->check(CLI::Range(1, 1024))
      ->needs(campaign);
  cmd->add_option("--plots", o->plots,
                  "With --campaign: draw roc.png (delay and missed detections against false "
                  "alarms per hour, per detector over its threshold scales) and "
                  "sensitivity_<fault>.png (delay and detected share against the fault size) "
                  "into this folder (gnuplot)")
      ->needs(campaign);
  cmd->add_flag("--report-only", o->report_only,
                "With --campaign: summarise the rows there are, run nothing")
      ->needs(campaign);
  cmd->add_option("--detector", o->detector, "Residual evaluation, or 'all' to compare the four")
      ->check(CLI::IsMember(DetectorChoices()))
      ->capture_default_str();
  cmd->add_option("--horizon", o->horizon_s,
                  "Seconds after a fault's onset within which it must be detected and diagnosed")
      ->check(PositiveSeconds())
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object instead of the tables");
  cmd->callback([o, exit_code, scenario, seeds, campaign] {
    RunGuarded("evaluate", exit_code, [&] {
      if (campaign->count() == 0 && (scenario->count() == 0 || seeds->count() == 0)) {
        throw InvalidArgument("give --scenario and --seeds, or --campaign");
      }
      return RunEvaluate(*o);
    });
  });
}

}  // namespace fdi::cli
