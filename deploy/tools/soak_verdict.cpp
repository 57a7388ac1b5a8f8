#include "soak_verdict.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>

namespace fdi::soak {
namespace {

// printf into a string: the table keeps the exact widths and number formats (%g, %+9.1f) that
// the soak's summaries have always had.
__attribute__((format(printf, 1, 2))) std::string Format(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  std::vsnprintf(out.data(), out.size() + 1, format, args);
  va_end(args);
  return out;
}

// A field as a number: its leading decimal number (sign, digits, fraction, exponent), else 0.
double NumberOf(const std::string& field) {
  static const std::regex kLeadingNumber(
      R"(^\s*[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?)");
  std::smatch m;
  if (!std::regex_search(field, m, kLeadingNumber)) return 0;
  return std::strtod(m.str(0).c_str(), nullptr);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string FieldAt(const std::vector<std::string>& fields, size_t one_based) {
  return one_based <= fields.size() ? fields[one_based - 1] : std::string();
}

// The median of values (the mean of the two middle ones for an even count).
double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

// The last 3 of values (0 for those before the first, as an awk array reads them).
std::vector<double> LastThree(const std::vector<double>& values) {
  std::vector<double> out;
  for (long i = static_cast<long>(values.size()) - 3; i < static_cast<long>(values.size()); ++i) {
    out.push_back(i >= 0 ? values[static_cast<size_t>(i)] : 0);
  }
  return out;
}

struct ProcessSeries {
  std::vector<double> time_s, rss_kib, fds;
  double cpu_sum = 0;
  int cpu_count = 0;
  double MeanCpu() const { return cpu_count ? cpu_sum / cpu_count : 0; }
};

template <typename Map>
auto ValueOr(const Map& map, const typename Map::key_type& key,
             typename Map::mapped_type fallback) {
  const auto it = map.find(key);
  return it == map.end() ? fallback : it->second;
}

}  // namespace

std::string KindOf(const std::string& process) {
  static const std::regex kInstanceSuffix("_[0-9]+$");
  return std::regex_replace(process, kInstanceSuffix, "");
}

std::vector<ProcessSample> ParseSoakCsv(std::istream& in) {
  std::vector<ProcessSample> samples;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = SplitCsvLine(line);
    ProcessSample s;
    s.time_s = NumberOf(FieldAt(f, 1));
    s.process = FieldAt(f, 2);
    s.rss_kib = NumberOf(FieldAt(f, 3));
    if (!FieldAt(f, 4).empty()) s.cpu_pct = NumberOf(FieldAt(f, 4));
    s.fds = NumberOf(FieldAt(f, 5));
    s.db_bytes = NumberOf(FieldAt(f, 7));
    samples.push_back(s);
  }
  return samples;
}

std::vector<PageSample> ParsePageCsv(std::istream& in) {
  std::vector<PageSample> samples;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = SplitCsvLine(line);
    if (FieldAt(f, 1) == "time_s") continue;
    PageSample s;
    s.time_s = NumberOf(FieldAt(f, 1));
    s.page_heap_kib = NumberOf(FieldAt(f, 2));
    s.dom_nodes = NumberOf(FieldAt(f, 6));
    s.event_listeners = NumberOf(FieldAt(f, 7));
    samples.push_back(s);
  }
  return samples;
}

Verdict Judge(const std::vector<ProcessSample>& samples,
              const std::optional<std::vector<PageSample>>& page, const VerdictOptions& options) {
  Verdict verdict;
  auto& lines = verdict.lines;
  if (samples.empty()) {
    lines.push_back("soak: FAIL no samples in the CSV");
    verdict.pass = false;
    return verdict;
  }
  std::vector<std::string> order;  // processes in the order of their first row
  std::map<std::string, ProcessSeries> series;
  std::vector<double> times;       // sample times in the order of their first row
  std::map<double, double> db_at;  // the history's size at each sample time (its first row)
  double end_s = 0;
  for (const auto& s : samples) {
    if (!series.count(s.process)) order.push_back(s.process);
    auto& p = series[s.process];
    p.time_s.push_back(s.time_s);
    p.rss_kib.push_back(s.rss_kib);
    p.fds.push_back(s.fds);
    if (s.cpu_pct) {
      p.cpu_sum += *s.cpu_pct;
      ++p.cpu_count;
    }
    end_s = std::max(end_s, s.time_s);
    if (db_at.emplace(s.time_s, s.db_bytes).second) times.push_back(s.time_s);
  }
  const double window_s = end_s / 4 < 60 ? end_s / 4 : 60;
  std::vector<std::string> notes, fails;
  lines.push_back(Format("%-18s %10s %10s %9s %7s %9s %9s %7s", "process", "base_MiB", "end_MiB",
                         "growth", "bound", "fds_base", "fds_end", "cpu_%"));
  for (const auto& name : order) {
    const auto& p = series.at(name);
    const std::string kind = KindOf(name);
    const std::string bound = ValueOr(options.rss_bound_mib, kind, std::string());
    const double warm_up_s = ValueOr(options.warm_up_s, kind, 0.0);
    const double from_s = warm_up_s > window_s ? warm_up_s : window_s;
    const size_t n = p.time_s.size();
    std::vector<double> base_rss, base_fds;
    for (size_t c = 0; c < n; ++c) {
      if (p.time_s[c] >= from_s && p.time_s[c] < from_s + window_s) {
        base_rss.push_back(p.rss_kib[c]);
        base_fds.push_back(p.fds[c]);
      }
    }
    const bool outlasts_window =
        !base_rss.empty() && n >= 3 && p.time_s[n - 3] >= from_s + window_s;
    if (from_s > window_s && !outlasts_window) {
      lines.push_back(Format("%-18s %10s %10.1f %9s %7s %9s %9g %7.1f", name.c_str(), "-",
                             p.rss_kib.back() / 1024, "-", bound.c_str(), "-", p.fds.back(),
                             p.MeanCpu()));
      notes.push_back(
          Format("soak: note %s: RSS growth not judged: its baseline is the median over "
                 "%g-%g s (it warms up for %g s) and this run ends at %g s",
                 name.c_str(), from_s, from_s + window_s, warm_up_s, end_s));
      continue;
    }
    if (base_rss.empty() || n < 3) {
      lines.push_back(Format("soak: FAIL %s: too few samples (%d) for a baseline over %g-%g s",
                             name.c_str(), static_cast<int>(n), from_s, from_s + window_s));
      verdict.pass = false;
      continue;
    }
    const double base = Median(base_rss) / 1024, end = Median(LastThree(p.rss_kib)) / 1024;
    const double growth = end - base;
    const double fds_base = Median(base_fds), fds_end = Median(LastThree(p.fds));
    lines.push_back(Format("%-18s %10.1f %10.1f %+9.1f %7s %9g %9g %7.1f", name.c_str(), base, end,
                           growth, bound.c_str(), fds_base, fds_end, p.MeanCpu()));
    if (!bound.empty() && growth > NumberOf(bound)) {
      fails.push_back(Format(
          "soak: FAIL %s: RSS grew %.1f MiB (baseline %.1f MiB, median over "
          "%g-%g s; end %.1f MiB, median of the last 3 samples) > bound %s MiB "
          "for %s",
          name.c_str(), growth, base, from_s, from_s + window_s, end, bound.c_str(), kind.c_str()));
      verdict.pass = false;
    }
    if (fds_end - fds_base > options.max_fd_growth) {
      fails.push_back(Format("soak: FAIL %s: open files grew from %g to %g (> %ld more)",
                             name.c_str(), fds_base, fds_end, options.max_fd_growth));
      verdict.pass = false;
    }
  }
  // The page, after a full garbage collection: its heap (JS + DOM + ArrayBuffer stores) and its
  // event listeners, baseline over [W, 2W).
  if (page) {
    const auto& rows = *page;
    const long n = static_cast<long>(rows.size());
    std::vector<double> base_heap, base_nodes, base_listeners;
    std::string base_window = Format("%g-%g s", window_s, 2 * window_s);
    for (const auto& r : rows) {
      if (r.time_s >= window_s && r.time_s < 2 * window_s) {
        base_heap.push_back(r.page_heap_kib);
        base_nodes.push_back(r.dom_nodes);
        base_listeners.push_back(r.event_listeners);
      }
    }
    // A page driver slowed by the load may have no line in the window: its first one after
    // (with 3 more after it).
    for (long c = 0; base_heap.empty() && c < n - 3; ++c) {
      if (rows[static_cast<size_t>(c)].time_s >= window_s) {
        const auto& r = rows[static_cast<size_t>(c)];
        base_heap = {r.page_heap_kib};
        base_nodes = {r.dom_nodes};
        base_listeners = {r.event_listeners};
        base_window = Format("%g s", r.time_s);
      }
    }
    if (base_heap.empty()) {
      fails.push_back(
          Format("soak: FAIL page: too few samples of the page (%ld) for a baseline "
                 "from %g s and 3 after it",
                 n, window_s));
      verdict.pass = false;
    } else {
      std::vector<double> heap, nodes, listeners;
      for (const auto& r : rows) {
        heap.push_back(r.page_heap_kib);
        nodes.push_back(r.dom_nodes);
        listeners.push_back(r.event_listeners);
      }
      const double base = Median(base_heap) / 1024, end = Median(LastThree(heap)) / 1024;
      const double growth = end - base;
      const std::string bound = ValueOr(options.rss_bound_mib, "page_heap", std::string());
      const double listeners_base = Median(base_listeners);
      const double listeners_end = Median(LastThree(listeners));
      lines.push_back(
          Format("%-18s %10.1f %10.1f %+9.1f %7s   (after a full GC; DOM nodes %g -> "
                 "%g, event listeners %g -> %g)",
                 "page_heap", base, end, growth, bound.c_str(), Median(base_nodes),
                 Median(LastThree(nodes)), listeners_base, listeners_end));
      if (!bound.empty() && growth > NumberOf(bound)) {
        fails.push_back(
            Format("soak: FAIL page_heap: the page's live heap grew %.1f MiB (baseline "
                   "%.1f MiB, median over %s; end %.1f MiB, median of the last 3 "
                   "samples) > bound %s MiB",
                   growth, base, base_window.c_str(), end, bound.c_str()));
        verdict.pass = false;
      }
      if (listeners_end - listeners_base > options.max_listener_growth) {
        fails.push_back(Format("soak: FAIL page: event listeners grew from %g to %g (> %ld more)",
                               listeners_base, listeners_end, options.max_listener_growth));
        verdict.pass = false;
      }
    }
  }
  // The history: bytes at W and at the end, per minute between them.
  double first_s = 0, first_bytes = 0;
  for (const double t : times) {
    if (t >= window_s) {
      first_s = t;
      first_bytes = db_at.at(t);
      break;
    }
  }
  const double end_bytes = ValueOr(db_at, end_s, 0.0);
  if (end_s > first_s) {
    lines.push_back(
        Format("history (alarms.sqlite + -wal): %lld bytes at %g s, %lld at %g s: %+.0f "
               "bytes/min",
               static_cast<long long>(first_bytes), first_s, static_cast<long long>(end_bytes),
               end_s, (end_bytes - first_bytes) / ((end_s - first_s) / 60)));
  }
  lines.insert(lines.end(), notes.begin(), notes.end());
  lines.insert(lines.end(), fails.begin(), fails.end());
  return verdict;
}

}  // namespace fdi::soak
