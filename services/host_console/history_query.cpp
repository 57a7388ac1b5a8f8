#include "history_query.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <iterator>
#include <sstream>

#include "fdi/common/error.hpp"

namespace fdi::services {

namespace {

// The most digits a limit may have: any more is beyond kMaxHistoryRows (and would not fit).
constexpr std::size_t kMaxLimitDigits = 6;

std::int64_t Time(const char* name, const std::string& v) {
  const std::optional<std::int64_t> ms = ParseTimeMs(v);
  if (!ms) {
    throw InvalidArgument(std::string(name) + " '" + v +
                          "': expected Unix seconds (0 .. 253402300799) or "
                          "YYYY-MM-DDTHH:MM:SS (UTC, 1970 .. 9999)");
  }
  return *ms;
}

std::int64_t Limit(const std::string& text) {
  const bool digits =
      !text.empty() && text.size() <= kMaxLimitDigits &&
      std::all_of(text.begin(), text.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
  const std::int64_t n = digits ? std::stoll(text) : 0;
  if (n < 1 || n > kMaxHistoryRows) {
    const std::string max = std::to_string(kMaxHistoryRows);
    throw InvalidArgument("limit '" + text.substr(0, 32) + "': expected an integer in 1.." + max +
                          " (at most " + max +
                          " rows a request; for older rows ask again with until=)");
  }
  return n;
}

}  // namespace

HistoryQuery MakeHistoryQuery(const std::optional<std::string>& since,
                              const std::optional<std::string>& until,
                              const std::optional<std::string>& levels,
                              const std::optional<std::string>& limit) {
  HistoryQuery q;
  // The limit first: the web API has always named a bad limit before a bad time or level.
  if (limit) q.limit = Limit(*limit);
  if (since) q.since_unix_ms = Time("since", *since);
  if (until) q.until_unix_ms = Time("until", *until);
  if (q.since_unix_ms && q.until_unix_ms && *q.until_unix_ms < *q.since_unix_ms) {
    throw InvalidArgument("until is before since");
  }
  if (levels) {
    static const char* kNames[] = {"system", "component", "communication", "data"};
    std::istringstream in(*levels);
    std::string name;
    while (std::getline(in, name, ',')) {
      if (name.empty()) continue;
      const auto* it = std::find(std::begin(kNames), std::end(kNames), name);
      if (it == std::end(kNames)) {
        throw InvalidArgument("level '" + name +
                              "': expected system, component, communication or data");
      }
      q.levels.push_back(static_cast<msg::AlarmLevel>(it - std::begin(kNames)));
    }
  }
  return q;
}

std::optional<std::int64_t> ParseTimeMs(const std::string& s) {
  // 1970-01-01 .. 9999-12-31T23:59:59 UTC: no change is received outside it, and a time far
  // beyond it (1e300) would not fit the milliseconds.
  constexpr double kMaxUnixSeconds = 253402300799.0;
  char* end = nullptr;
  const double secs = std::strtod(s.c_str(), &end);
  if (!s.empty() && end != s.c_str() && *end == '\0') {
    if (!(secs >= 0.0 && secs <= kMaxUnixSeconds)) return std::nullopt;  // NaN too
    return static_cast<std::int64_t>(std::llround(secs * 1000.0));
  }
  std::tm tm{};
  std::istringstream in(s);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  in >> std::ws;
  if (in.peek() == 'Z') in.get();
  if (in.peek() != std::char_traits<char>::eof()) return std::nullopt;
  const std::int64_t secs_iso = static_cast<std::int64_t>(timegm(&tm));
  if (secs_iso < 0 || secs_iso > static_cast<std::int64_t>(kMaxUnixSeconds)) return std::nullopt;
  return secs_iso * 1000;
}

}  // namespace fdi::services
