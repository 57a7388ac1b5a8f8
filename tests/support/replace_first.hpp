#pragma once
// A test input with one thing changed: the loaders' tests break a valid file one key at a time.
#include <gtest/gtest.h>

#include <string>

namespace fdi::test {

/// `text` with the first occurrence of `from` replaced by `to`; a test failure if it is not there.
inline std::string ReplaceFirst(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace fdi::test
