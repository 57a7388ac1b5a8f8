#include "plot_writer.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fdi::cli {

PlotWriter::PlotWriter(std::string dir, double sample_period_s)
    : dir_(std::move(dir)), sample_period_s_(sample_period_s) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create " + dir_ + ": " + ec.message());
}

void PlotWriter::Record(const pipeline::MonitorFrame& frame, const pipeline::FdiPipeline& fdi) {
  if (frame.t_s + 1e-9 < next_t_) return;
  next_t_ = frame.t_s + sample_period_s_;
  const pipeline::PipelineSnapshot& s = fdi.snapshot();
  if (channels_ == 0) {
    vehicles_ = fdi.vehicles();
    channels_ = static_cast<int>(s.residual.size());
    for (int v : fdi.channel_vehicle())
      channel_names_.push_back(v >= 0 ? "r" + std::to_string(v) : "");
  }
  std::vector<double> row{frame.t_s, s.desired_gap_m};
  for (Eigen::Index j = 0; j < s.spacing_m.size(); ++j) row.push_back(s.spacing_m(j));
  for (int j = 0; j < channels_; ++j) row.push_back(s.residual(j));
  for (int j = 0; j < channels_; ++j) row.push_back(s.threshold(j));
  for (int i = 0; i < vehicles_; ++i) {
    for (double ratio : s.component_ratio[i]) row.push_back(ratio);
  }
  rows_.push_back(std::move(row));
}

std::vector<std::string> PlotWriter::Write() const {
  if (rows_.empty()) return {};
  const std::string data = dir_ + "/series.dat";
  {
    std::ofstream out(data);
    out << "# t_s d_star spacings(" << vehicles_ - 1 << ") residuals(" << channels_
        << ") thresholds(" << channels_ << ") component_ratios(" << vehicles_ << "x6)\n";
    for (const auto& row : rows_) {
      for (size_t k = 0; k < row.size(); ++k) {
        out << (k ? " " : "") << (std::isfinite(row[k]) ? std::to_string(row[k]) : "NaN");
      }
      out << "\n";
    }
    if (!out) throw std::runtime_error("cannot write " + data);
  }
  const int spacing_col = 3, residual_col = spacing_col + vehicles_ - 1;
  const int threshold_col = residual_col + channels_, ratio_col = threshold_col + channels_;
  std::vector<std::string> pngs;
  std::string script = "set grid\nset datafile missing 'NaN'\nset key outside right\n";
  auto add = [&](const std::string& name, int height, const std::string& body) {
    script += "set terminal pngcairo size 1000," + std::to_string(height) +
              " font 'Sans,10'\nset output '" + dir_ + "/" + name + "'\n" + body +
              "unset multiplot\nunset output\n";
    pngs.push_back(dir_ + "/" + name);
  };

  // Spacings with their desired band (Fig. 6–7).
  char band[16];
  std::snprintf(band, sizeof band, "%g", pipeline::kSpacingPlotBand_m);
  const std::string b = band;
  std::string body =
      "set title 'Spacings (roadside sensor)'\nset xlabel 'time [s]'\n"
      "set ylabel 'spacing [m]'\nplot '" +
      data + "' using 1:($2-" + b + "):($2+" + b +
      ") with filledcurves fc rgb '#dde8f5' title 'd* ± " + b +
      " m', '' using 1:2 with lines dt 2 lc rgb 'black' title 'd*'";
  for (int j = 0; j < vehicles_ - 1; ++j) {
    body += ", '' using 1:" + std::to_string(spacing_col + j) + " with lines title 'd" +
            std::to_string(j) + "'";
  }
  add("spacings.png", 450, body + "\n");

  // Residuals with ±TA (Fig. 8–11).
  body = "set multiplot layout " + std::to_string(channels_) + ",1\nset xlabel 'time [s]'\n";
  for (int j = 0; j < channels_; ++j) {
    const std::string r = std::to_string(residual_col + j), ta = std::to_string(threshold_col + j);
    body += "set title 'Residual " + channel_names_[j] +
            " (filtered) and its threshold'\n"
            "set ylabel '[m/s]'\nplot '" +
            data + "' using 1:" + r + " with lines lw 1.5 title '" + channel_names_[j] +
            "', '' using 1:" + ta + " with lines lc rgb 'red' title '+TA', '' using 1:(-$" + ta +
            ") with lines lc rgb 'red' dt 2 title '-TA'\n";
  }
  add("residuals.png", 320 * std::max(1, channels_), body);

  // Component residual ratios per vehicle (Fig. 12–13).
  for (int i = 0; i < vehicles_; ++i) {
    body = "set title 'Vehicle " + std::to_string(i) +
           ": component residuals |R|/threshold'\nset xlabel 'time [s]'\nset ylabel 'ratio [-]'\n"
           "set logscale y\nset yrange [0.01:*]\nplot 1 with lines lc rgb 'red' lw 2 title "
           "'threshold'";
    for (int r = 0; r < 6; ++r) {
      body += ", '" + data + "' using 1:" + std::to_string(ratio_col + 6 * i + r) +
              " with lines title 'R" + std::to_string(r + 1) + "'";
    }
    add("components_vehicle" + std::to_string(i) + ".png", 400,
        body + "\nunset logscale y\nset yrange [*:*]\n");
  }
  const std::string script_path = dir_ + "/plots.gp";
  std::ofstream(script_path) << script;
  const int status =
      std::system(("gnuplot '" + script_path + "' 2>" + dir_ + "/gnuplot.log").c_str());
  if (status != 0) {
    throw std::runtime_error("gnuplot failed (is gnuplot installed? see " + dir_ + "/gnuplot.log)");
  }
  return pngs;
}

}  // namespace fdi::cli
