#include "fdi/pipeline/monitor_frame.hpp"

namespace fdi::pipeline {

void ToMonitorFrame(const sim::Frame& frame, MonitorFrame* out) {
  out->tick = frame.tick;
  out->t_s = frame.t_s;
  out->roadside_gap_m = frame.roadside_gap_m;
  out->samples = frame.samples;
}

MonitorFrame ToMonitorFrame(const sim::Frame& frame) {
  MonitorFrame f;
  ToMonitorFrame(frame, &f);
  return f;
}

}  // namespace fdi::pipeline
