#include "commands.hpp"

namespace fdi::cli {
void AddSimulateCommand(CLI::App& app, int* exit_code) {
  (void)app;
  (void)exit_code;
}
}  // namespace fdi::cli
