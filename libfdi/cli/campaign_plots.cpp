#include "campaign_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "evaluation.hpp"

namespace fdi::cli {

namespace {

std::string Figure(double x) {
  if (!std::isfinite(x)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// A gnuplot file name: letters, digits and _ only.
std::string FileSafe(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

// ", " between the series of a gnuplot `plot` command: series `index` (a block of `data`) with
// columns `columns` ("2:3") as a line titled `title`.
void AddSeries(std::string* plot, const std::string& data, int index, const char* columns,
               const std::string& title) {
  *plot += (plot->empty() ? "" : ", ") + ("'" + data + "' index ") + std::to_string(index) +
           " using " + columns + " with linespoints title '" + title + "'";
}

}  // namespace

std::vector<std::string> WriteCampaignPlots(const std::string& dir,
                                            const std::vector<CampaignRocPoint>& roc,
                                            const std::vector<CampaignSensitivityPoint>& points) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  std::vector<std::string> pngs;
  std::string script = "set grid\nset datafile missing 'NaN'\nset key outside right\n";
  // Six colours that read on white (gnuplot's fifth default is a pale yellow).
  int linetype = 0;
  for (const char* colour : {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#d62728", "#8c564b"}) {
    script += "set linetype " + std::to_string(++linetype) + " lc rgb '" + colour + "' lw 1.5\n";
  }

  // roc.dat: one block per detector (gnuplot index), its points by false-alarm rate.
  std::map<std::string, std::vector<const CampaignRocPoint*>> by_detector;
  for (const CampaignRocPoint& p : roc) by_detector[p.detector].push_back(&p);
  if (!by_detector.empty()) {
    const std::string data = dir + "/roc.dat";
    std::ofstream out(data);
    out << "# detector blocks: threshold_scale fa_per_hour(0 drawn at 0.1) delay_p50_s "
           "missed_pct delay_p95_s\n";
    std::string plot_delay, plot_tail, plot_missed;
    int index = 0;
    for (auto& [detector, ps] : by_detector) {
      std::sort(ps.begin(), ps.end(), [](const CampaignRocPoint* a, const CampaignRocPoint* b) {
        return a->threshold_scale < b->threshold_scale;
      });
      out << "# " << detector << "\n";
      for (const CampaignRocPoint* p : ps) {
        const double fa = p->false_alarms_per_hour();
        out << Figure(p->threshold_scale) << ' '
            << Figure(std::isfinite(fa) ? std::max(fa, 0.1) : fa) << ' '
            << Figure(EvaluationMetrics::DelayPercentile(p->detection_delays_s, 50)) << ' '
            << Figure(100.0 * p->missed_rate()) << ' '
            << Figure(EvaluationMetrics::DelayPercentile(p->detection_delays_s, 95)) << '\n';
      }
      out << "\n\n";
      AddSeries(&plot_delay, data, index, "2:3", detector);
      AddSeries(&plot_tail, data, index, "2:5", detector);
      AddSeries(&plot_missed, data, index, "2:4", detector);
      ++index;
    }
    if (!out) throw std::runtime_error("cannot write " + data);
    const std::string png = dir + "/roc.png";
    script += "set terminal pngcairo size 1000,1000 font 'Sans,10' noenhanced\nset output '" + png +
              "'\nset multiplot layout 3,1 title 'Detectors at equal false-alarm rates (points: "
              "threshold scales)'\nset logscale x\nset xlabel 'false alarms per hour (0 drawn "
              "at 0.1)'\nset ylabel 'detection delay p50 [s]'\nplot " +
              plot_delay + "\nset ylabel 'detection delay p95 [s]'\nplot " + plot_tail +
              "\nset ylabel 'missed detections [%]'\nset yrange [0:100]\nplot " + plot_missed +
              "\nunset multiplot\nunset output\nunset logscale x\nset yrange [*:*]\n";
    pngs.push_back(png);
  }

  // sensitivity_<class>.dat: per fault class, a block per detector at scale 1, by size.
  std::map<std::string, std::map<std::string, std::vector<const CampaignSensitivityPoint*>>> by;
  for (const CampaignSensitivityPoint& p : points) {
    if (p.threshold_scale != 1.0 || !std::isfinite(p.size())) continue;
    by[p.fault_class][p.detector].push_back(&p);
  }
  for (auto& [fault_class, detectors] : by) {
    const std::string name = "sensitivity_" + FileSafe(fault_class);
    const std::string data = dir + "/" + name + ".dat";
    std::ofstream out(data);
    out << "# " << fault_class
        << ": detector blocks: size delay_p50_s detected_pct isolated_right_pct\n";
    std::string plot_delay, plot_detected, plot_isolated;
    int index = 0;
    for (auto& [detector, ps] : detectors) {
      // Sizes pooled over signs (a bias of ±0.04 is one size): their runs together.
      struct Pooled {
        std::vector<double> delays;
        int detected = 0, correct = 0, runs = 0;
      };
      std::map<double, Pooled> by_size;
      for (const CampaignSensitivityPoint* p : ps) {
        Pooled& e = by_size[p->size()];
        e.delays.insert(e.delays.end(), p->detection_delays_s.begin(), p->detection_delays_s.end());
        e.detected += p->detected;
        e.correct += p->correct;
        e.runs += p->runs;
      }
      out << "# " << detector << "\n";
      for (const auto& [size, e] : by_size) {
        const int runs = e.runs;  // a structured binding cannot be captured (C++17)
        const auto share = [runs](int n) { return runs ? 100.0 * n / runs : NAN; };
        out << Figure(size) << ' ' << Figure(EvaluationMetrics::DelayPercentile(e.delays, 50))
            << ' ' << Figure(share(e.detected)) << ' ' << Figure(share(e.correct)) << '\n';
      }
      out << "\n\n";
      AddSeries(&plot_delay, data, index, "1:2", detector);
      AddSeries(&plot_detected, data, index, "1:3", detector);
      AddSeries(&plot_isolated, data, index, "1:4", detector);
      ++index;
    }
    if (!out) throw std::runtime_error("cannot write " + data);
    const std::string png = dir + "/" + name + ".png";
    script += "set terminal pngcairo size 1000,1000 font 'Sans,10' noenhanced\nset output '" + png +
              "'\nset multiplot layout 3,1 title '" + fault_class +
              ": sensitivity (threshold scale 1)'\nset xlabel 'fault size'\nset ylabel "
              "'detection delay p50 [s]'\nplot " +
              plot_delay + "\nset ylabel 'detected [%]'\nset yrange [0:105]\nplot " +
              plot_detected + "\nset ylabel 'isolated right [%]'\nplot " + plot_isolated +
              "\nunset multiplot\nunset output\nset yrange [*:*]\n";
    pngs.push_back(png);
  }
  if (pngs.empty()) return pngs;
  const std::string script_path = dir + "/campaign_plots.gp";
  std::ofstream(script_path) << script;
  const int status =
      std::system(("gnuplot '" + script_path + "' 2>'" + dir + "/gnuplot.log'").c_str());
  if (status != 0) {
    throw std::runtime_error("gnuplot failed (is gnuplot installed? see " + dir + "/gnuplot.log)");
  }
  return pngs;
}

}  // namespace fdi::cli
