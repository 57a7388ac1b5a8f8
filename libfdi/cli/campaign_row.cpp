// A campaign's rows as CSV: one table of columns says each column's name, how its field is
// written and how it is read back, so that the header, the writer and the reader cannot drift
// apart.
#include "campaign_row.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "campaign_number.hpp"
#include "fdi/common/error.hpp"

namespace fdi::cli {
namespace {

constexpr std::array<std::pair<CampaignOutcome, std::string_view>, 6> kOutcomes{{
    {CampaignOutcome::kCorrect, "correct"},
    {CampaignOutcome::kWrongVehicle, "wrong_vehicle"},
    {CampaignOutcome::kWrongComponent, "wrong_component"},
    {CampaignOutcome::kUndiagnosed, "none"},
    {CampaignOutcome::kUndetermined, "undetermined"},
    {CampaignOutcome::kFaultFree, "fault_free"},
}};

// How each type of field is written: numbers as CampaignNumber (NaN empty), flags as 1 or 0.
std::string Format(const std::string& s) { return s; }
std::string Format(int x) { return std::to_string(x); }
std::string Format(std::uint64_t x) { return std::to_string(x); }
std::string Format(double x) { return CampaignNumber(x); }
std::string Format(bool x) { return x ? "1" : "0"; }
std::string Format(CampaignOutcome x) { return std::string(ToString(x)); }

// How each is read back; false for a cell that is not one. An empty number is NaN; a whole
// number is a finite number without a fraction.
bool Parse(const std::string& cell, std::string* out) {
  *out = cell;
  return true;
}
bool Parse(const std::string& cell, double* out) {
  if (cell.empty()) {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  char* stop = nullptr;
  *out = std::strtod(cell.c_str(), &stop);
  return stop != cell.c_str() && *stop == '\0';
}
bool ParseWhole(const std::string& cell, long long* out) {
  double x = 0.0;
  if (!Parse(cell, &x) || !std::isfinite(x) || std::floor(x) != x) return false;
  *out = static_cast<long long>(x);
  return true;
}
template <class Int>
bool ParseInteger(const std::string& cell, Int* out) {
  long long x = 0;
  if (!ParseWhole(cell, &x)) return false;
  *out = static_cast<Int>(x);
  return true;
}
bool Parse(const std::string& cell, int* out) { return ParseInteger(cell, out); }
bool Parse(const std::string& cell, std::uint64_t* out) { return ParseInteger(cell, out); }
bool Parse(const std::string& cell, bool* out) {
  long long x = 0;
  if (!ParseWhole(cell, &x)) return false;
  *out = x != 0;
  return true;
}
bool Parse(const std::string& cell, CampaignOutcome* out) {
  const std::optional<CampaignOutcome> o = ParseCampaignOutcome(cell);
  if (o) *out = *o;
  return o.has_value();
}

struct Column {
  const char* name;
  std::string (*write)(const CampaignRow&);
  /// Sets the field from the cell; false if the cell is not a valid value of it.
  bool (*read)(const std::string& cell, CampaignRow* row);
};

bool AnyValue(const CampaignRow&) { return true; }
bool PositiveScale(const CampaignRow& r) { return r.threshold_scale > 0; }
bool ShareOfGains(const CampaignRow& r) { return r.gain_spread >= 0.0 && r.gain_spread < 1.0; }

// The column of CampaignRow::*Field; `valid` checks the value read beyond its type.
template <auto Field, bool (*Valid)(const CampaignRow&) = AnyValue>
constexpr Column Of(const char* name) {
  return {name, [](const CampaignRow& r) { return Format(r.*Field); },
          [](const std::string& cell, CampaignRow* r) {
            return Parse(cell, &(r->*Field)) && Valid(*r);
          }};
}

// The CSV's columns, in their order (new ones go at the end: older rows files stay readable
// only with the same header, so the order is the file format).
const Column kColumns[] = {
    Of<&CampaignRow::key>("key"),
    Of<&CampaignRow::scenario>("scenario"),
    Of<&CampaignRow::vehicles>("vehicles"),
    Of<&CampaignRow::detector>("detector"),
    Of<&CampaignRow::threshold_scale, PositiveScale>("threshold_scale"),
    Of<&CampaignRow::component>("component"),
    Of<&CampaignRow::kind>("kind"),
    Of<&CampaignRow::magnitude>("magnitude"),
    Of<&CampaignRow::fault_vehicle>("fault_vehicle"),
    Of<&CampaignRow::onset_s>("onset_s"),
    Of<&CampaignRow::seed>("seed"),
    Of<&CampaignRow::duration_s>("duration_s"),
    Of<&CampaignRow::fault_free_s>("fault_free_s"),
    Of<&CampaignRow::false_alarms>("false_alarms"),
    Of<&CampaignRow::system_false_alarms>("system_false_alarms"),
    Of<&CampaignRow::detected>("detected"),
    Of<&CampaignRow::detection_delay_s>("detection_delay_s"),
    Of<&CampaignRow::system_detected>("system_detected"),
    Of<&CampaignRow::system_detection_delay_s>("system_detection_delay_s"),
    Of<&CampaignRow::diagnosed_vehicle>("diagnosed_vehicle"),
    Of<&CampaignRow::diagnosed_component>("diagnosed_component"),
    Of<&CampaignRow::isolation_delay_s>("isolation_delay_s"),
    Of<&CampaignRow::outcome>("outcome"),
    Of<&CampaignRow::wall_s>("wall_s"),
    Of<&CampaignRow::gain_spread, ShareOfGains>("gain_spread"),
};
constexpr std::size_t kColumnCount = sizeof kColumns / sizeof kColumns[0];

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::string_view ToString(CampaignOutcome outcome) {
  for (const auto& [value, name] : kOutcomes) {
    if (value == outcome) return name;
  }
  return "unknown";
}

std::optional<CampaignOutcome> ParseCampaignOutcome(std::string_view name) {
  for (const auto& [value, n] : kOutcomes) {
    if (n == name) return value;
  }
  return std::nullopt;
}

std::string CampaignCsvHeader() {
  std::string h;
  for (std::size_t k = 0; k < kColumnCount; ++k)
    h += (k ? "," : "") + std::string(kColumns[k].name);
  return h;
}

std::string CampaignCsvLine(const CampaignRow& r) {
  std::string line;
  for (std::size_t k = 0; k < kColumnCount; ++k) line += (k ? "," : "") + kColumns[k].write(r);
  return line;
}

std::vector<CampaignRow> ReadCampaignRows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument(path + ": cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = CampaignCsvHeader();
  std::vector<CampaignRow> rows;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a row cut short by an interruption: not done
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line_no == 1) {
      if (line != header) {
        throw InvalidArgument(path + ":1: not a campaign's rows (expected the header " + header +
                              ")");
      }
      continue;
    }
    const std::vector<std::string> cells = Split(line);
    const auto bad = [&](const std::string& why) {
      return InvalidArgument(path + ":" + std::to_string(line_no) + ": malformed row (" + why +
                             ")");
    };
    if (cells.size() != kColumnCount) {
      throw bad(std::to_string(cells.size()) + " fields, expected " + std::to_string(kColumnCount));
    }
    CampaignRow r;
    for (std::size_t k = 0; k < kColumnCount; ++k) {
      if (!kColumns[k].read(cells[k], &r)) {
        throw bad(std::string(kColumns[k].name) + " '" + cells[k] + "'");
      }
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace fdi::cli
