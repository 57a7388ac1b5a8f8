#include "fdi/io/position_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "fdi/common/error.hpp"

namespace fdi::io {

void WritePositionFile(const std::string& path, const VehiclePosition& at) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) {
    throw InvalidArgument("cannot write the position file " + tmp + ": " + std::strerror(errno));
  }
  const int n = std::fprintf(f, "%.4f %.6f %.6f %.6f\n", at.t_s, at.s_m, at.x_m, at.y_m);
  const bool closed = std::fclose(f) == 0;
  if (n < 0 || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw InvalidArgument("cannot write the position file " + path + ": " + std::strerror(errno));
  }
}

std::optional<VehiclePosition> ReadPositionFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return std::nullopt;
  VehiclePosition at;
  const int n = std::fscanf(f, "%lf %lf %lf %lf", &at.t_s, &at.s_m, &at.x_m, &at.y_m);
  std::fclose(f);
  if (n != 4 || !std::isfinite(at.t_s) || !std::isfinite(at.s_m) || !std::isfinite(at.x_m) ||
      !std::isfinite(at.y_m)) {
    return std::nullopt;
  }
  return at;
}

}  // namespace fdi::io
