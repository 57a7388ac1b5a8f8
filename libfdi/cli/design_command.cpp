// fdi design: synthesise the system-level residual-generator bank (DESIGN §4) and report its
// channels, DC gains and fault signature.
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fdi/common/error.hpp"
#include "fdi/geometric/bank_analysis.hpp"
#include "fdi/geometric/monitor_bank.hpp"
#include "fdi/model/monitor_model.hpp"

namespace fdi::cli {
namespace {

struct DesignOptions {
  int vehicles = 0;
  std::vector<double> gains;  // empty: k_i = 1
  double pole = -2.0;
  double period = 0.01;
  bool continuous = false;
  std::string channels = "followers";
  std::string model = "corrected";
  bool json = false;
};

geometric::ChannelSet ParseChannels(const std::string& s) {
  if (s == "spacings") return geometric::ChannelSet::kSpacings;
  if (s == "all") return geometric::ChannelSet::kAllVehicles;
  return geometric::ChannelSet::kFollowers;
}

// Rejects what the library would also reject, with the option's name in the message.
void Validate(const DesignOptions& o) {
  if (o.vehicles < 2) {
    throw InvalidArgument("--vehicles must be at least 2 (got " + std::to_string(o.vehicles) + ")");
  }
  if (!o.gains.empty() && static_cast<int>(o.gains.size()) != o.vehicles) {
    throw InvalidArgument("--gains needs one gain per vehicle (" + std::to_string(o.vehicles) +
                          "), got " + std::to_string(o.gains.size()));
  }
  for (size_t i = 0; i < o.gains.size(); ++i) {
    if (!(std::isfinite(o.gains[i]) && o.gains[i] > 0.0)) {
      std::ostringstream os;
      os << "--gains: k" << i << " must be positive and finite (got " << o.gains[i] << ")";
      throw InvalidArgument(os.str());
    }
  }
  if (!(std::isfinite(o.pole) && o.pole < 0.0)) {
    std::ostringstream os;
    os << "--pole must be negative and finite (got " << o.pole << ")";
    throw InvalidArgument(os.str());
  }
  if (!o.continuous && !(std::isfinite(o.period) && o.period > 0.0)) {
    std::ostringstream os;
    os << "--period must be positive and finite (got " << o.period
       << "); use --continuous for a continuous-time design";
    throw InvalidArgument(os.str());
  }
}

nlohmann::json PoleJson(std::complex<double> p) {
  if (std::abs(p.imag()) <= 1e-12 * std::max(1.0, std::abs(p))) return p.real();
  return nlohmann::json{{"re", p.real()}, {"im", p.imag()}};
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

std::string FormatPole(std::complex<double> p) {
  char buf[64];
  if (std::abs(p.imag()) <= 1e-12 * std::max(1.0, std::abs(p))) {
    std::snprintf(buf, sizeof buf, "%.6g", p.real());
  } else {
    std::snprintf(buf, sizeof buf, "%.4g%+.4gi", p.real(), p.imag());
  }
  return buf;
}

int RunDesign(const DesignOptions& o) {
  Validate(o);
  model::PlatoonParams params = model::PlatoonParams::Uniform(o.vehicles);
  if (!o.gains.empty()) params.gains = o.gains;
  const model::ModelVariant variant =
      o.model == "paper" ? model::ModelVariant::kPaper : model::ModelVariant::kCorrected;
  const model::MonitorModel m = model::BuildMonitorModel(params, variant);
  const geometric::ChannelSet set = ParseChannels(o.channels);
  geometric::ResidualDesignOptions options;
  options.period_s = o.continuous ? 0.0 : o.period;
  options.poles = {o.pole};
  const geometric::ResidualBankDesign bank = geometric::DesignMonitorBank(m, set, options);
  const geometric::BankAnalysis analysis = geometric::AnalyzeBank(bank);
  const int n = o.vehicles;
  const int nc = static_cast<int>(bank.channels.size());

  if (o.json) {
    nlohmann::json j;
    j["vehicles"] = n;
    j["channel_set"] = geometric::ToString(set);
    j["model"] = o.model;
    j["discrete"] = bank.discrete();
    j["period"] = bank.discrete() ? nlohmann::json(bank.period_s) : nlohmann::json(nullptr);
    j["pole"] = o.pole;
    j["pole_domain"] = bank.discrete() ? "z" : "s";
    nlohmann::json channels = nlohmann::json::array();
    for (int c = 0; c < nc; ++c) {
      const geometric::ChannelDesign& ch = bank.channels[c];
      nlohmann::json poles = nlohmann::json::array();
      if (ch.feasible()) {
        for (const auto& p : ch.placement.achieved) poles.push_back(PoleJson(p));
      }
      nlohmann::json jc{{"residual", ch.name},
                        {"vehicle", geometric::ChannelVehicle(set, c)},
                        {"isolable", ch.feasible()},
                        {"status", geometric::ToString(ch.status)},
                        {"dim_W", ch.W.dimension()},
                        {"dim_S", ch.S.dimension()},
                        {"poles", poles},
                        {"reason", ch.reason}};
      if (ch.feasible()) {
        jc["pole_error"] = ch.placement.max_pole_error;
        jc["eigenvector_condition"] = ch.placement.eigenvector_condition;
        jc["friend_residual"] = ch.friend_residual;
        jc["iterations_W"] = ch.W.iterations;
        jc["iterations_S"] = ch.S.iterations;
        jc["subspace_gap"] = NumberOrNull(std::min(ch.W.SmallestGap(), ch.S.SmallestGap()));
      }
      channels.push_back(jc);
    }
    j["channels"] = channels;
    nlohmann::json dc = nlohmann::json::array();
    nlohmann::json sig = nlohmann::json::array();
    for (int c = 0; c < nc; ++c) {
      nlohmann::json row = nlohmann::json::array(), srow = nlohmann::json::array();
      for (int i = 0; i < n; ++i) {
        row.push_back(NumberOrNull(analysis.dc_gain(c, i)));
        srow.push_back(analysis.signature(c, i) < 0 ? nlohmann::json(nullptr)
                                                    : nlohmann::json(analysis.signature(c, i)));
      }
      dc.push_back(row);
      sig.push_back(srow);
    }
    j["dc_gain"] = dc;
    j["signature"] = sig;
    nlohmann::json faults = nlohmann::json::array();
    for (int i = 0; i < n; ++i) {
      nlohmann::json res = nlohmann::json::array();
      for (int c : analysis.omega[i]) res.push_back(bank.channels[c].name);
      faults.push_back({{"vehicle", i},
                        {"isolability", geometric::ToString(analysis.isolability[i])},
                        {"residuals", res}});
    }
    j["faults"] = faults;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }

  std::printf("Residual bank: %d vehicles, %s channels, %s model, ", n, geometric::ToString(set),
              o.model.c_str());
  if (bank.discrete()) {
    std::printf("discrete design on the ZOH plant, T = %g s, pole %g 1/s (z = %.6g)\n",
                bank.period_s, o.pole, std::exp(o.pole * bank.period_s));
  } else {
    std::printf("continuous design, pole %g 1/s\n", o.pole);
  }
  std::printf("\n%-8s %-7s %-21s %5s %5s  %-12s %s\n", "residual", "vehicle", "status", "dim W",
              "dim S", "poles", "reason");
  for (int c = 0; c < nc; ++c) {
    const geometric::ChannelDesign& ch = bank.channels[c];
    std::string poles = "-";
    if (ch.feasible()) {
      poles.clear();
      for (const auto& p : ch.placement.achieved)
        poles += (poles.empty() ? "" : ",") + FormatPole(p);
    }
    std::printf("%-8s %-7d %-21s %5d %5d  %-12s %s\n", ch.name.c_str(),
                geometric::ChannelVehicle(set, c), geometric::ToString(ch.status), ch.W.dimension(),
                ch.S.dimension(), poles.c_str(), ch.reason.c_str());
  }
  std::printf("\nDC gain from a unit fault of vehicle i (columns) to each residual (rows):\n%-8s",
              "");
  for (int i = 0; i < n; ++i) std::printf(" %9s", ("v" + std::to_string(i)).c_str());
  std::printf("\n");
  for (int c = 0; c < nc; ++c) {
    std::printf("%-8s", bank.channels[c].name.c_str());
    for (int i = 0; i < n; ++i) {
      const double g = analysis.dc_gain(c, i);
      if (std::isfinite(g)) {
        std::printf(" %9.4f", std::abs(g) < 5e-13 ? 0.0 : g);
      } else {
        std::printf(" %9s", "-");
      }
    }
    std::printf("\n");
  }
  std::printf("\nFaults (single-fault assumption, Definition 1):\n");
  for (int i = 0; i < n; ++i) {
    std::string res;
    for (int c : analysis.omega[i]) res += (res.empty() ? "" : ", ") + bank.channels[c].name;
    std::printf("  vehicle %d: %s (residuals: %s)\n", i,
                geometric::ToString(analysis.isolability[i]), res.empty() ? "none" : res.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddDesignCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Synthesise the system-level geometric residual-generator bank (one residual per fault "
      "channel, blind to the other channels) for a platoon and print, per residual, its status, "
      "dim W*, dim S*, placed poles and reason, the DC gains from each vehicle's fault and which "
      "faults are isolable. The design is discrete (zero-order hold, --period) unless "
      "--continuous is given.");
  cmd->add_option("--vehicles", options->vehicles, "Number of vehicles n (at least 2)")->required();
  cmd->add_option("--gains", options->gains,
                  "Controller gains k0,k1,...,k(n-1), one per vehicle, positive (default all 1)")
      ->delimiter(',');
  cmd->add_option("--pole", options->pole,
                  "Continuous-time pole lambda of every residual filter, negative, 1/s; a "
                  "discrete design places z = exp(lambda T)")
      ->capture_default_str();
  auto* period = cmd->add_option("--period", options->period,
                                 "Sample period T in seconds, positive (discrete design)")
                     ->capture_default_str();
  cmd->add_flag("--continuous", options->continuous,
                "Continuous-time design instead of the discrete one (excludes --period)")
      ->excludes(period);
  cmd->add_option("--channels", options->channels,
                  "Fault channels: followers (e_1..e_{n-1}), spacings (g_0..g_{n-2}) or all "
                  "(e_0..e_{n-1}, reported not isolable)")
      ->check(CLI::IsMember({"followers", "spacings", "all"}))
      ->capture_default_str();
  cmd->add_option("--model", options->model,
                  "Monitor model: corrected (DESIGN 3.2) or paper (the paper's last row of A)")
      ->check(CLI::IsMember({"corrected", "paper"}))
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "Print one JSON object instead of the table");
  cmd->callback([options, exit_code] {
    RunGuarded("design", exit_code, [&] { return RunDesign(*options); });
  });
}

}  // namespace fdi::cli
