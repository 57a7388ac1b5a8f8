#pragma once

#include <string>

#include "fdi/common/error.hpp"

namespace fdi::io {

/// "FILE:LINE: KEY: problem" (no line where it is 0, no key where it is empty): the message of
/// a loader's error.
std::string FormatFileError(const std::string& file, int line, const std::string& key,
                            const std::string& problem);

/// A mistake in an input file (a scenario, a site inventory, a campaign): names the file, the
/// line and the key. what() is FormatFileError's.
class FileError : public InvalidArgument {
 public:
  FileError(std::string file, int line, std::string key, const std::string& problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when unknown.
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace fdi::io
