#pragma once

#include <string>
#include <vector>

#include "motorway_file.hpp"

namespace fdi::motorway {

/// A time interval [from_s, to_s) of the run.
struct Interval {
  double from_s = 0;
  double to_s = 0;
  double length_s() const { return to_s - from_s; }
};

/// Where an RSU hears every vehicle of a platoon (each within its range).
struct Coverage {
  std::string rsu;
  Interval when;
};

/// Who is responsible for a platoon over an interval: `rsu`, or "" for a gap (no RSU hears
/// the whole platoon: a communication alarm of the platoon, not a sensor diagnosis).
struct Responsibility {
  std::string rsu;
  Interval when;
};

/// The platoon's monitoring moves from `from` to `to` at t_s. overlap_s: how long before it
/// both had heard the whole platoon (0 after a gap, gap_s its length).
struct Handover {
  std::string from, to;
  double t_s = 0;
  double overlap_s = 0;
  double gap_s = 0;
};

/// The road seen from one platoon: the RSUs that hear it, who is responsible, when it moves.
struct PlatoonPlan {
  int platoon = 0;
  std::vector<Coverage> coverage;        ///< By start time.
  std::vector<Responsibility> timeline;  ///< Back to back over the run.
  std::vector<Handover> handovers;
  std::vector<Interval> gaps;  ///< The timeline's "" entries.
};

/// The plan of every platoon of the motorway, sampled every `step_s` over the run: an RSU hears
/// the platoon while |position of every vehicle − its position| ≤ its range; the responsible
/// RSU is the one that began to hear it last (the next one takes over as the platoon enters its
/// coverage), kept while it hears it; none while none does.
/// @throws fdi::InvalidArgument for step_s not > 0.
std::vector<PlatoonPlan> PlanMotorway(const Motorway& m, double step_s = 0.01);

}  // namespace fdi::motorway
