#include "evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fdi::cli {
namespace {

std::string Label(int vehicle, const std::string& component) {
  return "vehicle " + std::to_string(vehicle) + " " + component;
}

bool IsAlarm(const decision::FdiEvent& e) { return e.type == decision::EventType::kAlarmRaised; }

}  // namespace

double EvaluationMetrics::DelayPercentile(const std::vector<double>& delays, double p) {
  if (delays.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> d = delays;
  std::sort(d.begin(), d.end());
  // Nearest-rank percentile.
  const size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * d.size()));
  return d[std::clamp<size_t>(rank, 1, d.size()) - 1];
}

void ScoreRun(const DiagnosisResult& run, double horizon_s, double settle_s, EvaluationMetrics* m) {
  ++m->seeds;
  std::vector<sim::FaultSpec> faults = run.faults;
  std::sort(faults.begin(), faults.end(),
            [](const sim::FaultSpec& a, const sim::FaultSpec& b) { return a.start_s < b.start_s; });

  // Fault-free intervals: before the first onset, and after the last fault ended + settle.
  const double first_onset =
      faults.empty() ? run.duration_s : std::min(faults.front().start_s, run.duration_s);
  double all_clear = -1.0;  // time from which no fault is active or settling any more
  bool permanent = false;
  for (const sim::FaultSpec& f : faults) {
    if (std::isfinite(f.end_s))
      all_clear = std::max(all_clear, f.end_s + settle_s);
    else
      permanent = true;
  }
  auto fault_free = [&](double t) {
    if (t < first_onset) return true;
    return !permanent && all_clear >= 0 && t >= all_clear;
  };
  double free_s = first_onset;
  if (!permanent && all_clear >= 0 && all_clear < run.duration_s)
    free_s += run.duration_s - all_clear;
  m->fault_free_hours += free_s / 3600.0;

  for (const decision::FdiEvent& e : run.events) {
    if (IsAlarm(e) && fault_free(e.t_s)) ++m->false_alarms;
    if (e.type == decision::EventType::kDiagnosisCorrected) ++m->corrections;
    if (decision::IsDiagnosis(e.type) && fault_free(e.t_s)) {
      ++m->confusion["none"][Label(e.vehicle, e.component)];
    }
  }

  for (size_t k = 0; k < faults.size(); ++k) {
    const sim::FaultSpec& f = faults[k];
    ++m->faults;
    double window_end = f.start_s + horizon_s;
    if (k + 1 < faults.size()) window_end = std::min(window_end, faults[k + 1].start_s);
    const std::string truth = Label(f.vehicle, std::string(sim::ComponentName(f.component)));
    bool detected = false, diagnosed = false;
    for (const decision::FdiEvent& e : run.events) {
      if (e.t_s < f.start_s || e.t_s >= window_end) continue;
      if (!detected && IsAlarm(e)) {
        detected = true;
        m->detection_delays_s.push_back(e.t_s - f.start_s);
      }
      if (!diagnosed && decision::IsDiagnosis(e.type)) {
        diagnosed = true;
        const std::string said = Label(e.vehicle, e.component);
        ++m->confusion[truth][said];
        if (said == truth) {
          ++m->correctly_isolated;
          m->isolation_delays_s.push_back(e.t_s - f.start_s);
          if (std::isfinite(e.onset_s)) m->after_alarm_delays_s.push_back(e.t_s - e.onset_s);
        }
      }
    }
    if (!detected) ++m->missed;
    if (!diagnosed) ++m->confusion[truth]["none"];
  }
}

}  // namespace fdi::cli
