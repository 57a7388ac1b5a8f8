#pragma once
// The soak's verdict (deploy/soak.sh, docs/ROBUSTNESS.md "Soak"): the growth of each process's
// RSS and open files, and of the page's live heap and event listeners, judged on the samples
// that deploy/soak.sh wrote (soak.csv, page.csv). Deaths and stalls are judged live by the
// script; this is what a CSV alone can tell, so `deploy/soak.sh --check CSV` gives the same
// lines as the run that wrote it.
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fdi::soak {

// One row of soak.csv (time_s,process,rss_kib,cpu_pct,fds,threads,db_bytes); cpu_pct is empty in
// a process's first row.
struct ProcessSample {
  double time_s = 0;
  std::string process;
  double rss_kib = 0;
  std::optional<double> cpu_pct;
  double fds = 0;
  double db_bytes = 0;
};

// One row of page.csv (time_s,page_heap_kib,js_heap_kib,dom_heap_kib,backing_store_kib,dom_nodes,
// event_listeners,documents): what the page holds after a full garbage collection.
struct PageSample {
  double time_s = 0;
  double page_heap_kib = 0;
  double dom_nodes = 0;
  double event_listeners = 0;
};

struct VerdictOptions {
  // RSS growth bound per kind (vehicle_agent, rsu_monitor, ..., page_heap), in MiB, as given:
  // the text is printed in the table as it is. A kind without a bound is reported, not judged.
  std::map<std::string, std::string> rss_bound_mib;
  // Warm-up per kind [s]: its baseline starts no earlier (chromium: 360 s).
  std::map<std::string, double> warm_up_s;
  long max_fd_growth = 16;
  long max_listener_growth = 64;
};

struct Verdict {
  std::vector<std::string> lines;  // the table, the history line, the notes, the FAIL lines
  bool pass = true;
};

// The kind of a process: its name without a trailing _<digits> (vehicle_agent_3 ->
// vehicle_agent).
std::string KindOf(const std::string& process);

// The rows of soak.csv / page.csv after their header (the first line); empty lines skipped.
// Numbers are read as awk reads them: a leading decimal number, else 0.
std::vector<ProcessSample> ParseSoakCsv(std::istream& in);
std::vector<PageSample> ParsePageCsv(std::istream& in);

// The verdict (deploy/soak.sh --help, "Fails"): T = the last sample's time, W = min(60 s, T/4);
// a kind's baseline is the median of its samples in [B, B + W) with B = max(W, its warm-up), its
// end the median of its last 3 samples; a kind whose warm-up the run does not outlast (no
// baseline sample, or its last 3 samples not all after the window) is reported in a note. The
// page (when `page` is given) has its baseline over [W, 2W) (or its first sample after W when a
// slowed driver wrote none there). Fails when a growth exceeds its bound.
Verdict Judge(const std::vector<ProcessSample>& samples,
              const std::optional<std::vector<PageSample>>& page, const VerdictOptions& options);

}  // namespace fdi::soak
