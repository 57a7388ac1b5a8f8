#!/usr/bin/env bash
# Lints every shell script of the project with shellcheck: deploy/ (its scripts, deploy/lib,
# deploy/security), the tests' scripts (tests/**/*.sh), benchmarks/*.sh and .ci/run, following
# the files they source. Run by CTest as lint.shellcheck. A finding is fixed, or silenced on its
# line with `# shellcheck disable=SCxxxx  # why` where the code is right.
#
#   deploy/lint_shell.sh [FILE...]   (default: every script above)
#
# Exit status: shellcheck's (0: no finding); 2 when shellcheck is not installed (deploy/setup.sh
# installs it).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
command -v shellcheck >/dev/null ||
  { echo "lint_shell.sh: shellcheck is not installed (deploy/setup.sh installs it)" >&2; exit 2; }
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <({ find deploy tests benchmarks -name '*.sh' -not -path '*/node_modules/*'; echo .ci/run; } | sort)
fi
shellcheck --external-sources --source-path=SCRIPTDIR "${files[@]}"
echo "lint_shell.sh: ${#files[@]} scripts, no finding"
