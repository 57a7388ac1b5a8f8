#pragma once

#include <cstdio>
#include <string>

#include "fdi/pipeline/monitor_frame.hpp"

namespace fdi::io {

/// Reads a recorded log in the format of RunCsvWriter (the columns the monitor needs; truth
/// columns are ignored) and yields one MonitorFrame per tick.
class RunCsvReader {
 public:
  /// @throws fdi::InputError (bad input) if the file cannot be opened or lacks a needed column
  ///         (the message names the file and the column).
  explicit RunCsvReader(const std::string& path);
  ~RunCsvReader();
  RunCsvReader(const RunCsvReader&) = delete;
  RunCsvReader& operator=(const RunCsvReader&) = delete;

  /// Reads the next tick's rows into *frame. Returns false at the end of the file.
  /// @throws fdi::InputError naming the file and line for a malformed row (wrong field
  ///         count, a non-number, a tick that does not increase, a vehicle id out of order,
  ///         a tick with another number of vehicles than the first).
  bool Next(pipeline::MonitorFrame* frame);

  /// Number of vehicles (the rows of the first tick).
  int vehicles() const { return vehicles_; }
  const std::string& path() const { return path_; }

 private:
  bool ReadRow();
  [[noreturn]] void Fail(const std::string& problem) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  long line_number_ = 0;
  int vehicles_ = 0;
  std::int64_t last_tick_ = 0;
  std::vector<int> column_;  // index of each needed field in a row
  std::string line_;
  std::vector<double> row_;  // parsed needed fields of the pending row
  bool have_pending_ = false;
};

}  // namespace fdi::io
