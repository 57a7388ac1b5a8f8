#include "fdi/io/file_error.hpp"

#include <sstream>

namespace fdi::io {

std::string FormatFileError(const std::string& file, int line, const std::string& key,
                            const std::string& problem) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ":" << line;
  os << ": ";
  if (!key.empty()) os << key << ": ";
  os << problem;
  return os.str();
}

FileError::FileError(std::string file, int line, std::string key, const std::string& problem)
    : InvalidArgument(FormatFileError(file, line, key, problem)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

}  // namespace fdi::io
