// One run of a campaign: simulated, diagnosed and scored into its row.
#include "campaign_runner.hpp"

#include <chrono>

#include "diagnosis_run.hpp"
#include "evaluation.hpp"
#include "fdi/decision/residual_evaluator.hpp"

namespace fdi::cli {

CampaignRow RunCampaignRun(const Campaign& campaign, const CampaignRun& run) {
  const auto t0 = std::chrono::steady_clock::now();
  DiagnosisSource source;
  source.scenario = run.scenario;
  source.seed = run.seed;
  source.detector = *decision::ParseDetectorKind(run.detector);
  source.threshold_scale = run.threshold_scale;
  source.gain_spread = run.gain_spread;
  source.vehicles = run.vehicles;
  source.duration_s = campaign.duration_s;
  source.faults =
      run.fault ? std::vector<sim::FaultSpec>{*run.fault} : std::vector<sim::FaultSpec>{};
  const DiagnosisResult result = RunDiagnosis(source);

  CampaignRow row;
  row.key = run.Key();
  row.scenario = run.scenario_name;
  row.vehicles = run.vehicles;
  row.detector = run.detector;
  row.threshold_scale = run.threshold_scale;
  row.gain_spread = run.gain_spread;
  row.seed = run.seed;
  row.duration_s = result.duration_s;
  const FaultFreeTime fault_free(result.faults, result.duration_s, campaign.horizon_s);
  row.fault_free_s = fault_free.seconds;
  for (const decision::FdiEvent& e : result.events) {
    if (IsAlarm(e) && fault_free.Contains(e.t_s)) {
      ++row.false_alarms;
      row.system_false_alarms += e.level == decision::EventLevel::kSystem;
    }
  }
  if (!run.fault) {
    row.outcome = CampaignOutcome::kFaultFree;
    // A diagnosis in a fault-free run is a false one: the first is kept in the row.
    for (const decision::FdiEvent& e : result.events) {
      if (!decision::IsDiagnosis(e.type)) continue;
      row.diagnosed_vehicle = e.vehicle;
      row.diagnosed_component = e.component;
      break;
    }
  } else {
    const sim::FaultSpec& f = *run.fault;
    row.component = sim::ComponentName(f.component);
    row.kind = sim::FaultKindName(f.kind);
    row.magnitude = f.value.value_or(std::numeric_limits<double>::quiet_NaN());
    row.fault_vehicle = f.vehicle;
    row.onset_s = f.start_s;
    const double window_end = f.start_s + campaign.horizon_s;
    const FaultScore s = ScoreFault(result.events, f, window_end);
    const FaultScore system =
        ScoreFault(result.events, f, window_end, decision::EventLevel::kSystem);
    row.system_detected = system.detected;
    row.system_detection_delay_s = system.detection_delay_s;
    row.detected = s.detected;
    row.detection_delay_s = s.detection_delay_s;
    row.diagnosed_vehicle = s.diagnosed_vehicle;
    row.diagnosed_component = s.diagnosed_component;
    if (!s.diagnosed) {
      row.outcome = CampaignOutcome::kUndiagnosed;
    } else if (s.undetermined() && s.diagnosed_vehicle == f.vehicle) {
      row.outcome = CampaignOutcome::kUndetermined;
    } else if (s.correct(f)) {
      row.outcome = CampaignOutcome::kCorrect;
      row.isolation_delay_s = s.isolation_delay_s;
    } else {
      row.outcome = s.diagnosed_vehicle == f.vehicle ? CampaignOutcome::kWrongComponent
                                                     : CampaignOutcome::kWrongVehicle;
    }
  }
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

}  // namespace fdi::cli
