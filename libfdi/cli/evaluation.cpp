#include "evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fdi::cli {
namespace {

std::string Label(int vehicle, const std::string& component) {
  return "vehicle " + std::to_string(vehicle) + " " + component;
}

}  // namespace

bool IsAlarm(const decision::FdiEvent& e) {
  return e.type == decision::EventType::kAlarmRaised ||
         (decision::IsDiagnosis(e.type) && e.level == decision::EventLevel::kData);
}

double EvaluationMetrics::DelayPercentile(const std::vector<double>& delays, double p) {
  if (delays.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> d = delays;
  std::sort(d.begin(), d.end());
  // Nearest-rank percentile.
  const size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * d.size()));
  return d[std::clamp<size_t>(rank, 1, d.size()) - 1];
}

FaultFreeTime::FaultFreeTime(const std::vector<sim::FaultSpec>& faults, double duration_s,
                             double settle_s) {
  first_onset_ = duration_s;
  for (const sim::FaultSpec& f : faults) {
    first_onset_ = std::min(first_onset_, f.start_s);
    if (std::isfinite(f.end_s))
      all_clear_ = std::max(all_clear_, f.end_s + settle_s);
    else
      permanent_ = true;
  }
  seconds = first_onset_;
  if (!permanent_ && all_clear_ >= 0 && all_clear_ < duration_s) seconds += duration_s - all_clear_;
}

bool FaultFreeTime::Contains(double t_s) const {
  if (t_s < first_onset_) return true;
  return !permanent_ && all_clear_ >= 0 && t_s >= all_clear_;
}

bool FaultScore::correct(const sim::FaultSpec& f) const {
  return diagnosed && diagnosed_vehicle == f.vehicle &&
         diagnosed_component == sim::ComponentName(f.component);
}

FaultScore ScoreFault(const std::vector<decision::FdiEvent>& events, const sim::FaultSpec& f,
                      double window_end, std::optional<decision::EventLevel> alarm_level) {
  FaultScore s;
  for (const decision::FdiEvent& e : events) {
    if (e.t_s < f.start_s || e.t_s >= window_end) continue;
    if (!s.detected && IsAlarm(e) && (!alarm_level || e.level == *alarm_level)) {
      s.detected = true;
      s.detection_delay_s = e.t_s - f.start_s;
    }
    // The first definite diagnosis; an undetermined one only until a definite one comes.
    if ((!s.diagnosed || s.undetermined()) && decision::IsDiagnosis(e.type) &&
        !(s.diagnosed && e.component == decision::kUndeterminedComponent)) {
      s.diagnosed = true;
      s.diagnosed_vehicle = e.vehicle;
      s.diagnosed_component = e.component;
      s.isolation_delay_s = e.t_s - f.start_s;
      if (std::isfinite(e.onset_s)) s.after_alarm_s = e.t_s - e.onset_s;
    }
  }
  return s;
}

void ScoreRun(const DiagnosisResult& run, double horizon_s, double settle_s, EvaluationMetrics* m) {
  ++m->seeds;
  std::vector<sim::FaultSpec> faults = run.faults;
  std::sort(faults.begin(), faults.end(),
            [](const sim::FaultSpec& a, const sim::FaultSpec& b) { return a.start_s < b.start_s; });
  const FaultFreeTime fault_free(faults, run.duration_s, settle_s);
  m->fault_free_hours += fault_free.seconds / 3600.0;

  for (const decision::FdiEvent& e : run.events) {
    if (IsAlarm(e) && fault_free.Contains(e.t_s)) ++m->false_alarms;
    if (e.type == decision::EventType::kDiagnosisCorrected) ++m->corrections;
    if (decision::IsDiagnosis(e.type) && fault_free.Contains(e.t_s)) {
      ++m->confusion["none"][Label(e.vehicle, e.component)];
    }
  }

  for (size_t k = 0; k < faults.size(); ++k) {
    const sim::FaultSpec& f = faults[k];
    ++m->faults;
    double window_end = f.start_s + horizon_s;
    if (k + 1 < faults.size()) window_end = std::min(window_end, faults[k + 1].start_s);
    const std::string truth = Label(f.vehicle, std::string(sim::ComponentName(f.component)));
    const FaultScore s = ScoreFault(run.events, f, window_end);
    if (s.detected) {
      m->detection_delays_s.push_back(s.detection_delay_s);
    } else {
      ++m->missed;
    }
    if (!s.diagnosed) {
      ++m->confusion[truth]["none"];
      continue;
    }
    ++m->confusion[truth][Label(s.diagnosed_vehicle, s.diagnosed_component)];
    if (s.correct(f)) {
      ++m->correctly_isolated;
      m->isolation_delays_s.push_back(s.isolation_delay_s);
      if (std::isfinite(s.after_alarm_s)) m->after_alarm_delays_s.push_back(s.after_alarm_s);
    }
  }
}

}  // namespace fdi::cli
