#!/usr/bin/env bash
# Installs everything platoon-fdi needs (Debian 12): the system packages, then the web
# console's front-end packages from npm (services/host_console/web, from its package-lock.json).
# Idempotent: what is already installed is skipped, with one line per part when all is present.
set -euo pipefail

top=$(cd "$(dirname "$0")/.." && pwd)

packages=(
  build-essential cmake ninja-build pkg-config clang-format ccache
  libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libcereal-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools libsqlite3-dev libsqlitecpp-dev
  libcpp-httplib-dev libtinyxml2-dev chromium iproute2 iptables socat libnetfilter-queue-dev
  prometheus-cpp-dev prometheus curl jq libssl-dev openssl
  # deploy/fuzz.sh: clang (clang-14) and libFuzzer with the sanitizer runtimes
  # (libclang-rt-14-dev: libclang_rt.fuzzer-x86_64.a); /usr/bin/time for its CPU figures.
  clang libclang-rt-14-dev time
  # The test lint.shellcheck (deploy/lint_shell.sh).
  shellcheck
  # deploy/netlab.sh clock: libfaketime (libfaketimeMT.so.1) shifts a lab host's wall clock.
  faketime
)
# Node.js and npm for the front end: Debian's, unless the machine already has them (a
# NodeSource nodejs bundles npm and conflicts with Debian's npm package).
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "setup: packages done"
fi

# npm ci when node_modules is missing or older than the lock file.
web=$top/services/host_console/web
stamp=$web/node_modules/.package-lock.json
if [ -f "$stamp" ] && [ ! "$web/package-lock.json" -nt "$stamp" ]; then
  echo "setup: web console packages present"
else
  echo "setup: npm ci in services/host_console/web"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
fi

# UDP socket buffers: the services ask for 4 MiB (--socket-buffer; with the kernel's default
# of 208 KiB a process starved of CPU drops datagrams and vehicles are called silent:
# docs/ROBUSTNESS.md, "CPU overload"). The kernel caps what a process may ask for at
# net.core.rmem_max / wmem_max: raised to 4 MiB where lower (never lowered), kept across
# reboots in /etc/sysctl.d. Where it cannot be (no root, a container), the services say so.
want=4194304
low=()
for key in rmem_max wmem_max; do
  have=$(cat "/proc/sys/net/core/$key" 2>/dev/null || echo "$want")
  [ "$have" -lt "$want" ] && low+=("net.core.$key=$want")
done
if [ ${#low[@]} -eq 0 ]; then
  echo "setup: UDP socket buffer caps ≥ $want bytes"
else
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  if printf '%s\n' "# platoon-fdi (deploy/setup.sh): UDP socket buffers of 4 MiB" "${low[@]}" |
    "${sudo_cmd[@]}" tee /etc/sysctl.d/90-platoon-fdi.conf >/dev/null 2>&1 &&
    "${sudo_cmd[@]}" sysctl -q -w "${low[@]}" >/dev/null 2>&1; then
    echo "setup: raised ${low[*]} (/etc/sysctl.d/90-platoon-fdi.conf)"
  else
    echo "setup: could not raise ${low[*]}: the services' 4 MiB UDP buffers stay capped (they say so)" >&2
  fi
fi
