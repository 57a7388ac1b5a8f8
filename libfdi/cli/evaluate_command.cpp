// fdi evaluate: Monte Carlo over seeds of one scenario, per detector (a campaign:
// campaign_command).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign_command.hpp"
#include "commands.hpp"
#include "evaluation.hpp"
#include "fdi/cli/option_checks.hpp"
#include "fdi/common/error.hpp"
#include "fdi/decision/residual_evaluator.hpp"
#include "figure_json.hpp"

namespace fdi::cli {
namespace {

struct EvaluateOptions {
  std::string scenario;
  int seeds = 20;
  std::string detector = "adaptive";
  double horizon_s = 10.0;
  bool json = false;
  CampaignOptions campaign;  ///< With --campaign (its file set): a campaign instead.
};

void Progress(const std::string& detector, int done, int total) {
  const bool tty = isatty(STDERR_FILENO) != 0;
  const int width = 30, filled = width * done / total;
  if (tty) {
    std::fprintf(stderr, "\r%-15s [%s%s] %d/%d seeds", detector.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total);
    if (done == total) std::fprintf(stderr, "\n");
  } else if (done == total || done % std::max(1, total / 10) == 0) {
    std::fprintf(stderr, "%s: %d/%d seeds\n", detector.c_str(), done, total);
  }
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
  std::printf("%-15s %8s %10s %7s %10s %10s %9s %10s %10s %10s %10s %6s\n", "detector", "FA/hour",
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
    std::printf("%-15s %8.1f %10d %4d/%-2d %10s %10s %4d/%-4d %10s %10s %10s %10s %6d\n",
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

// --detector: one of the detectors, or all of them.
std::vector<std::string> DetectorChoices() {
  std::vector<std::string> choices = decision::DetectorNames();
  choices.emplace_back("all");
  return choices;
}

int RunEvaluate(const EvaluateOptions& o) {
  if (!o.campaign.file.empty()) {
    CampaignOptions c = o.campaign;
    c.json = o.json;
    return RunCampaign(c);
  }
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
      cmd->add_option("--campaign", o->campaign.file,
                      "A fault campaign (YAML, deploy/campaigns/): a grid of scenarios, platoon "
                      "sizes, detectors, faults and seeds, run in parallel, one CSV row per run "
                      "(--rows), resumed where it stopped, summarised per fault class")
          ->check(CLI::ExistingFile)
          ->excludes(scenario)
          ->excludes(seeds);
  cmd->add_option("--rows", o->campaign.rows,
                  "With --campaign: the CSV of the runs' rows (default <name>.rows.csv here); "
                  "the runs it has are not run again")
      ->needs(campaign);
  cmd->add_option("--jobs", o->campaign.jobs,
                  "With --campaign: runs at once (default: one per core)")
      ->check(CLI::Range(1, 1024))
      ->needs(campaign);
  cmd->add_option(
         "--plots", o->campaign.plots,
         "With --campaign: draw roc.png (delay p50 and p95 and missed detections against false "
         "alarms per hour, per detector over its threshold scales) and "
         "sensitivity_<fault>.png (delay, detected share and isolated-right share against the "
         "fault size) "
         "into this folder (gnuplot)")
      ->needs(campaign);
  cmd->add_flag("--report-only", o->campaign.report_only,
                "With --campaign: summarise the rows there are, run nothing")
      ->needs(campaign);
  cmd->add_option("--detector", o->detector, "Residual evaluation, or 'all' to compare them all")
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
