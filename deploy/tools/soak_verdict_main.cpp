// soak_verdict: the growth verdict of deploy/soak.sh on its soak.csv (and page.csv): the table
// of every process's RSS and open files, the page's heap, the history's growth, then a
// "soak: FAIL ..." line per bound exceeded. Exit status 0 within the bounds, 1 beyond one, 2 on
// bad usage.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <regex>

#include "soak_verdict.hpp"

namespace {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitBadUsage = 2;

// KIND=VALUE pairs into map; VALUE a decimal number >= 0 (kept as written for bounds).
template <typename Value>
void AddPairs(const std::vector<std::string>& pairs, const std::string& option,
              std::map<std::string, Value>* map) {
  static const std::regex kPair(R"(^([A-Za-z0-9_]+)=([0-9]+([.][0-9]+)?)$)");
  for (const auto& pair : pairs) {
    std::smatch m;
    if (!std::regex_match(pair, m, kPair)) {
      throw CLI::ValidationError(option, "'" + pair + "': expected KIND=NUMBER (a number >= 0)");
    }
    if constexpr (std::is_same_v<Value, std::string>) {
      (*map)[m.str(1)] = m.str(2);
    } else {
      (*map)[m.str(1)] = std::stod(m.str(2));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The soak's growth verdict on soak.csv (and page.csv) written by deploy/soak.sh."};
  std::string soak_csv, page_csv;
  std::vector<std::string> bounds, warm_ups;
  fdi::soak::VerdictOptions options;
  app.add_option("soak_csv", soak_csv,
                 "soak.csv: time_s,process,rss_kib,cpu_pct,fds,threads,db_bytes")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--page-csv", page_csv, "page.csv of the same run: the page's heap and listeners")
      ->check(CLI::ExistingFile);
  app.add_option("--rss-bound", bounds, "KIND=MiB: the RSS growth bound of a kind (repeatable)");
  app.add_option("--warm-up", warm_ups, "KIND=S: a kind's warm-up, its baseline's earliest start");
  app.add_option("--max-fd-growth", options.max_fd_growth, "open files' growth bound")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-listener-growth", options.max_listener_growth,
                 "the page's event listeners' growth bound")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
    AddPairs(bounds, "--rss-bound", &options.rss_bound_mib);
    AddPairs(warm_ups, "--warm-up", &options.warm_up_s);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitPass : kExitBadUsage;
  }
  std::ifstream soak_in(soak_csv);
  const auto samples = fdi::soak::ParseSoakCsv(soak_in);
  std::optional<std::vector<fdi::soak::PageSample>> page;
  if (!page_csv.empty()) {
    std::ifstream page_in(page_csv);
    page = fdi::soak::ParsePageCsv(page_in);
  }
  const auto verdict = fdi::soak::Judge(samples, page, options);
  for (const auto& line : verdict.lines) std::cout << line << '\n';
  return verdict.pass ? kExitPass : kExitFail;
}
