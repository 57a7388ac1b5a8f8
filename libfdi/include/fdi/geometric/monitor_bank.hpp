#pragma once

#include <Eigen/Dense>
#include <string>

#include "fdi/geometric/residual_generator_design.hpp"
#include "fdi/model/monitor_model.hpp"

namespace fdi::geometric {

/// Which fault channels of the platoon monitor model the bank isolates (DESIGN §3.3).
enum class ChannelSet {
  kFollowers,    ///< e_1..e_{n−1}: one residual per follower (the default).
  kSpacings,     ///< g_0..g_{n−2}, the columns of model.G: one residual per spacing.
  kAllVehicles,  ///< e_0..e_{n−1}: not isolable (Theorem 1 fails), kept to report it.
};

/// "followers", "spacings", "all".
const char* ToString(ChannelSet set);

/// The n×f fault directions of `set`.
Eigen::MatrixXd ChannelDirections(const model::MonitorModel& model, ChannelSet set);

/// The vehicle associated with channel j of `set`: j + 1 for followers and spacings (g_j is
/// spacing d_j, whose rear vehicle is j + 1), j for all vehicles. Its residual is named
/// "r<vehicle>".
int ChannelVehicle(ChannelSet set, int j);

/// The plant (A, B, C, c_z) of the monitor model, so that the filters take raw spacings z and
/// e(t) = model.Exogenous(v_ref, d*).
LinearPlant MonitorPlant(const model::MonitorModel& model);

/// DesignResidualBank for the monitor model and a channel set; channels are named r<vehicle>.
/// @throws fdi::InvalidArgument as DesignResidualBank.
ResidualBankDesign DesignMonitorBank(const model::MonitorModel& model,
                                     ChannelSet set = ChannelSet::kFollowers,
                                     const ResidualDesignOptions& options = {});

}  // namespace fdi::geometric
