#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace fdi::cli {

/// A number as a campaign writes it in its run keys, rows and messages: %.9g (enough digits for
/// the values of a campaign file to read back the same), empty for NaN.
inline std::string CampaignNumber(double x) {
  if (std::isnan(x)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

}  // namespace fdi::cli
