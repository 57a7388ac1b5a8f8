#!/usr/bin/env bash
# deploy/systemd: the units pass `systemd-analyze verify` with their paths pointed at this build
# (the binaries exist, the directives are known), restart a failure but not status 2, and stop
# with SIGINT. Skipped (77) without systemd-analyze.
set -euo pipefail
SRC=${FDI_SOURCE_DIR:?} BIN=${FDI_BIN:?}
command -v systemd-analyze >/dev/null || { echo "no systemd-analyze: skipped"; exit 77; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/fdi_systemd.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL [systemd_units]: $*" >&2; exit 1; }
cp "$SRC/deploy/systemd/platoon-fdi.env" "$WORK/"
for u in "$SRC"/deploy/systemd/*.service; do
  sed -e "s|/opt/platoon-fdi/bin|$BIN|g" -e "s|/etc/platoon-fdi/platoon-fdi.env|$WORK/platoon-fdi.env|" \
    "$u" >"$WORK/$(basename "$u")"
  grep -q '^Restart=on-failure$' "$u" || fail "$(basename "$u"): no Restart=on-failure"
  grep -q '^RestartPreventExitStatus=2$' "$u" || fail "$(basename "$u"): restarts a configuration error"
  grep -q '^KillSignal=SIGINT$' "$u" || fail "$(basename "$u"): not stopped with SIGINT"
done
cd "$WORK"
for u in fdi-rsu-monitor.service fdi-host-console.service fdi-vehicle-agent@1.service; do
  out=$(systemd-analyze verify --man=no "$WORK/${u/@1/@}" "$u" 2>&1) || fail "$u: $out"
  # verify prints warnings for unknown directives or missing binaries but may still exit 0.
  [ -z "$(echo "$out" | grep -v 'is not a valid unit name\|Failed to prepare filename' || true)" ] ||
    fail "$u: $out"
  echo "ok $u"
done
