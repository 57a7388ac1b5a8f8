#!/usr/bin/env bash
# Paper scenario C under DDS Security (deploy/security/make_pki.sh: authenticated, encrypted,
# access-controlled by role): every service with --secure and its own identity; the console's
# SQLite history ends with exactly the two diagnoses of DESIGN §7, as in the plain run.
source "$(dirname "$0")/lib.sh"

PKI=$WORK/pki
"$SRC/deploy/security/make_pki.sh" --out "$PKI" --days 2 >"$WORK/make_pki.log" 2>&1 ||
  fail "make_pki.sh failed: $(cat "$WORK/make_pki.log")"
DDS_ARGS+=(--secure "$PKI")

start_console console
start_platoon "$SRC/deploy/scenarios/paper_c.yaml" "${SECURE_SCALE:-4}" 58
end_paper_c_run 160

log "$(monitor_summary)"
for f in monitor agent0 agent1 agent2 console; do
  grep -q "security: identity" "$WORK/$f.log" || fail "$f did not run secure"
done
expect_paper_c_diagnoses
[ "$(count_json '"level":"communication"')" -eq 0 ] || fail "unexpected communication alarm"
STATUS=0
log "ok"
