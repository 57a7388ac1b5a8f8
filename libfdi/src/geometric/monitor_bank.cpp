#include "fdi/geometric/monitor_bank.hpp"

namespace fdi::geometric {

const char* ToString(ChannelSet set) {
  switch (set) {
    case ChannelSet::kFollowers:
      return "followers";
    case ChannelSet::kSpacings:
      return "spacings";
    case ChannelSet::kAllVehicles:
      return "all";
  }
  return "unknown";
}

Eigen::MatrixXd ChannelDirections(const model::MonitorModel& model, ChannelSet set) {
  const int n = model.vehicles();
  switch (set) {
    case ChannelSet::kFollowers:
      return model.L.rightCols(n - 1);
    case ChannelSet::kSpacings:
      return model.G;
    case ChannelSet::kAllVehicles:
      return model.L;
  }
  return model.L;
}

int ChannelVehicle(ChannelSet set, int j) { return set == ChannelSet::kAllVehicles ? j : j + 1; }

LinearPlant MonitorPlant(const model::MonitorModel& model) {
  return {model.A, model.B, model.C, model.c_z};
}

ResidualBankDesign DesignMonitorBank(const model::MonitorModel& model, ChannelSet set,
                                     const ResidualDesignOptions& options) {
  ResidualBankDesign design =
      DesignResidualBank(MonitorPlant(model), ChannelDirections(model, set), options);
  for (size_t j = 0; j < design.channels.size(); ++j) {
    design.channels[j].name = "r" + std::to_string(ChannelVehicle(set, static_cast<int>(j)));
  }
  return design;
}

}  // namespace fdi::geometric
