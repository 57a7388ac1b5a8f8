#include "web_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "fdi/services/conversions.hpp"

namespace fdi::services {

namespace {

using Json = nlohmann::ordered_json;

// nlohmann writes NaN and ±Inf as null; said here so that the API's promise is visible.
Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// A plotted value to 6 significant digits (far below a pixel), which nlohmann then writes in
// its shortest form: a 20-vehicle StatusPoint shrinks from ≈4.6 KB to ≈2.8 KB (measured).
Json PlotNumber(double v) {
  if (!std::isfinite(v)) return nullptr;
  if (v == 0.0) return 0.0;
  const double scale = std::pow(10.0, 5 - static_cast<int>(std::floor(std::log10(std::abs(v)))));
  return std::round(v * scale) / scale;
}

// Text from the wire or a URL may be any bytes: invalid UTF-8 is replaced, never thrown on.
std::string Dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace

std::string AlarmEntryJson(const BoardEntry& e) {
  const msg::Alarm& a = e.latest.alarm;
  Json j;
  j["alarm_id"] = a.alarm_id();
  j["platoon"] = a.platoon_id();
  j["event"] = EventName(a.event());
  j["level"] = LevelName(a.level());
  j["severity"] = SeverityName(a);
  j["isa_state"] = IsaStateName(e.state());
  j["active"] = e.active();
  j["acknowledged"] = e.acknowledged();
  j["ack_operator"] = e.ack ? Json(e.ack->operator_name) : Json(nullptr);
  j["ack_unix_ms"] = e.ack ? Json(e.ack->unix_ms) : Json(nullptr);
  j["spacing"] = a.spacing();
  j["vehicle"] = a.vehicle();
  j["component"] = a.component_name();
  if (!a.candidates().empty()) j["candidates"] = a.candidates();
  j["residual"] = a.residual();
  j["value"] = Number(a.value());
  j["threshold"] = Number(a.threshold());
  j["t_s"] = Number(a.t_s());
  j["onset_s"] = Number(a.onset_s());
  j["message"] = a.message();
  j["raised_unix_ms"] = e.raised_unix_ms;
  j["changed_unix_ms"] = e.latest.received_unix_ms;
  j["seq"] = a.seq();
  j["monitor_run"] = a.monitor_run();
  if (!a.rsu().empty()) j["rsu"] = a.rsu();
  j["row"] = e.latest.row;
  return Dump(j);
}

std::string StatusPointJson(const msg::FleetStatus& s, std::int64_t received_unix_ms,
                            StatusDetail detail, const ConsoleClock& console) {
  const bool full = detail == StatusDetail::kFull;
  auto numbers = [](const std::vector<double>& v) {
    Json a = Json::array();
    for (double x : v) a.push_back(PlotNumber(x));
    return a;
  };
  Json j;
  j["platoon"] = s.platoon_id();
  j["tick"] = s.tick();
  j["t_s"] = Number(s.t_s());
  j["desired_spacing_m"] = PlotNumber(s.desired_spacing_m());
  j["spacing_band_m"] = Number(s.spacing_band_m());
  j["spacing_m"] = numbers(s.spacing_m());
  j["residual_names"] = s.residual_name();
  j["residual"] = numbers(s.residual());
  j["threshold"] = numbers(s.threshold());
  Json components = Json::array();
  for (std::size_t k = 0; k < s.component_residual_name().size(); ++k) {
    components.push_back(
        Json{{"name", s.component_residual_name()[k]},
             {"label", k < s.component_residual_label().size() ? s.component_residual_label()[k]
                                                               : std::string()}});
  }
  j["component_residuals"] = std::move(components);
  Json vehicles = Json::array();
  for (const msg::VehicleStatus& v : s.vehicles()) {
    Json vehicle{{"id", v.vehicle_id()},
                 {"state", VehicleStateName(v.state())},
                 {"ratio", numbers(v.component_ratio())}};
    if (full) {
      vehicle["net"] = Json{{"loss_pct", PlotNumber(v.loss_pct())},
                            {"p50_ms", PlotNumber(v.latency_p50_ms())},
                            {"p99_ms", PlotNumber(v.latency_p99_ms())},
                            {"received", v.samples_received()},
                            {"lost", v.samples_lost()},
                            {"late", v.late_samples()},
                            {"duplicate", v.duplicate_samples()},
                            {"restarts", v.seq_restarts()}};
      // Its host clock against the platoon clock, and the monitor's exchange with its agent
      // (left out while its agent has not answered).
      if (v.clock_stratum() >= 0)
        vehicle["clock"] = Json{{"host_offset_ms", PlotNumber(v.host_clock_offset_ms())},
                                {"uncertainty_ms", PlotNumber(v.clock_uncertainty_ms())},
                                {"round_trip_ms", PlotNumber(v.clock_round_trip_ms())},
                                {"stratum", v.clock_stratum()}};
    }
    vehicles.push_back(std::move(vehicle));
  }
  j["vehicles"] = std::move(vehicles);
  j["frames"] = s.frames();
  j["incomplete_frames"] = s.incomplete_frames();
  j["rejected_samples"] = s.late_samples() + s.duplicate_samples() + s.unknown_samples() +
                          s.foreign_writer_samples() + s.invalid_samples();
  if (full) {
    j["network"] =
        Json{{"window_s", Number(s.network_window_s())},
             {"latency_method", s.latency_method()},
             {"window_frames", s.window_frames()},
             {"window_incomplete_frames", s.window_incomplete_frames()},
             {"bridged_samples", s.bridged_samples()},
             {"monitor_clock_offset_ms", PlotNumber(s.monitor_clock_offset_ms())},
             {"monitor_clock_uncertainty_ms", PlotNumber(s.monitor_clock_uncertainty_ms())},
             {"console_clock_offset_ms", PlotNumber(console.offset_ms)},
             {"console_clock_uncertainty_ms", PlotNumber(console.uncertainty_ms)}};
  }
  // Which monitor run speaks (a restart shows as a new run) and whether it decides yet.
  j["monitor_run"] = Json{{"id", s.monitor_run()},
                          {"started_unix_ms", s.monitor_started_unix_ms()},
                          {"first_frame_t_s", Number(s.first_frame_t_s())},
                          {"warmed_up", s.warmed_up()}};
  // A motorway's: the RSU responsible now ("" for a monitor of no motorway).
  j["rsu"] = s.rsu();
  j["received_unix_ms"] = received_unix_ms;
  return Dump(j);
}

std::string PlatoonSummaryJson(const msg::FleetStatus& s) {
  Json states{{"OK", 0}, {"WARN", 0}, {"ERROR", 0}, {"STALE", 0}};
  double worst = -1.0;
  std::int64_t worst_vehicle = -1;
  for (const msg::VehicleStatus& v : s.vehicles()) {
    const std::string name = VehicleStateName(v.state());
    const std::string& st = states.contains(name) ? name : std::string("STALE");
    states[st] = states[st].get<int>() + 1;
    for (double r : v.component_ratio()) {
      if (std::isfinite(r) && r > worst) {
        worst = r;
        worst_vehicle = v.vehicle_id();
      }
    }
  }
  double worst_system = -1.0;
  for (std::size_t c = 0; c < s.residual().size() && c < s.threshold().size(); ++c) {
    const double r = std::abs(s.residual()[c]) / s.threshold()[c];
    if (std::isfinite(r)) worst_system = std::max(worst_system, r);
  }
  Json j;
  j["t_s"] = Number(s.t_s());
  j["monitor_run"] = s.monitor_run();
  j["run_ended"] = s.run_ended();
  j["warmed_up"] = s.warmed_up();
  j["rsu"] = s.rsu();
  j["vehicles"] = s.vehicles().size();
  j["states"] = std::move(states);
  j["worst_ratio"] = worst >= 0 ? PlotNumber(worst) : Json(nullptr);
  j["worst_ratio_vehicle"] = worst_vehicle;
  j["worst_system_ratio"] = worst_system >= 0 ? PlotNumber(worst_system) : Json(nullptr);
  j["frames"] = s.frames();
  j["incomplete_frames"] = s.incomplete_frames();
  return Dump(j);
}

std::string ErrorJson(int status, const std::string& message) {
  return Dump(Json{{"error", message}, {"status", status}});
}

std::string ChangeJsonLine(const StoredChange& c) {
  const msg::Alarm& a = c.alarm;
  // The event's own JSON (the fields of `fdi diagnose --events`), then the console's.
  Json j = decision::ToJson(ToFdiEvent(a));
  j["alarm_id"] = a.alarm_id();
  j["state"] = StateName(a.state());
  j["seq"] = a.seq();
  j["monitor_run"] = a.monitor_run();
  j["platoon"] = a.platoon_id();
  // A motorway's: who published it; a handover's "from" and "to".
  if (!a.rsu().empty()) j["rsu"] = a.rsu();
  if (a.event() == msg::EVENT_HANDOVER) {
    j["from"] = a.from_rsu();
    j["to"] = a.rsu();
  }
  j["id"] = c.row;
  j["received_unix_ms"] = c.received_unix_ms;
  j["acknowledged"] = c.acknowledged;
  j["ack_operator"] = c.acknowledged ? Json(c.ack_operator) : nullptr;
  return Dump(j);
}

}  // namespace fdi::services
