#include "motorway_plan.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "fdi/common/error.hpp"
#include "radio_range.hpp"

namespace fdi::motorway {
namespace {

PlatoonPlan PlanOne(const Motorway& m, const MotorwayPlatoon& p, double step_s) {
  PlatoonPlan plan;
  plan.platoon = p.platoon;
  const long steps = static_cast<long>(std::ceil(m.duration_s / step_s - 1e-9));
  std::map<std::string, double> heard_since;  // RSUs hearing the platoon now → since when
  std::string responsible;
  double responsible_since = 0.0;
  std::string last_responsible;    // before a gap
  std::vector<RadioRange> ranges;  // of each RSU, in m.rsus' order
  for (const Rsu& r : m.rsus) ranges.emplace_back(p, r);
  auto close = [&](double t) {
    if (t > responsible_since) plan.timeline.push_back({responsible, {responsible_since, t}});
    if (responsible.empty() && t > responsible_since) {
      plan.gaps.push_back({responsible_since, t});
    }
  };
  for (long k = 0; k <= steps; ++k) {
    const double t = std::min(k * step_s, m.duration_s);
    const bool end = k == steps;
    // Who hears it now: coverage intervals open and close.
    for (std::size_t j = 0; j < m.rsus.size(); ++j) {
      const Rsu& r = m.rsus[j];
      const bool hears = !end && ranges[j].ReachesAll(t);
      const auto it = heard_since.find(r.name);
      if (hears && it == heard_since.end()) heard_since[r.name] = t;
      if (!hears && it != heard_since.end()) {
        plan.coverage.push_back({r.name, {it->second, t}});
        heard_since.erase(it);
      }
    }
    if (end) break;
    // The responsible one: the RSU that began to hear it last, kept while it hears it.
    std::string newest;
    double newest_since = -1.0;
    for (const auto& [name, since] : heard_since) {
      if (since > newest_since) newest = name, newest_since = since;
    }
    const bool still = !responsible.empty() && heard_since.count(responsible);
    std::string next = responsible;
    if (!newest.empty() && (!still || newest_since > heard_since[responsible])) next = newest;
    if (!still && newest.empty()) next.clear();
    if (k == 0) {
      responsible = next;
      last_responsible = next;
      continue;
    }
    if (next == responsible) continue;
    close(t);
    if (!next.empty()) {
      Handover h;
      h.to = next;
      h.t_s = t;
      if (!responsible.empty()) {
        h.from = responsible;  // its overlap: below, once its coverage has ended
      } else {
        h.from = last_responsible;
        h.gap_s = t - responsible_since;
      }
      // Not a handover: the first RSU after a start outside every coverage.
      if (!h.from.empty() && h.from != h.to) plan.handovers.push_back(h);
      last_responsible = next;
    }
    responsible = next;
    responsible_since = t;
  }
  close(m.duration_s);
  std::sort(plan.coverage.begin(), plan.coverage.end(),
            [](const Coverage& a, const Coverage& b) { return a.when.from_s < b.when.from_s; });
  // The overlap of a handover without a gap: until the former RSU stops hearing the platoon.
  for (Handover& h : plan.handovers) {
    if (h.gap_s > 0.0) continue;
    for (const Coverage& c : plan.coverage) {
      if (c.rsu == h.from && c.when.from_s <= h.t_s && h.t_s < c.when.to_s) {
        h.overlap_s = c.when.to_s - h.t_s;
      }
    }
  }
  return plan;
}

}  // namespace

std::vector<PlatoonPlan> PlanMotorway(const Motorway& m, double step_s) {
  if (!(step_s > 0.0)) throw InvalidArgument("a motorway plan's step must be > 0");
  std::vector<PlatoonPlan> plans;
  for (const MotorwayPlatoon& p : m.platoons) plans.push_back(PlanOne(m, p, step_s));
  return plans;
}

}  // namespace fdi::motorway
