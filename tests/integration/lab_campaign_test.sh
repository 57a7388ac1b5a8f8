#!/usr/bin/env bash
# `deploy/netlab.sh campaign` end to end on the smallest grid: one run of paper C (time-scale 10,
# 58 s) with 5 % loss into the monitor's host. Its table row says what the history holds (both
# diagnoses right, none missed or false, no communication alarm, every published change
# stored), and the plots are drawn.
source "$(dirname "$0")/lib.sh"
lab_require

out=$WORK/campaign
"$SRC/deploy/netlab.sh" campaign --name "camp$DOMAIN" --build-dir "$(dirname "$BIN")" --out "$out" \
  --time-scale 10 --duration 58 --loss 5 --delay 0 --cut "" --partition-console 0 >"$WORK/campaign.log" 2>&1 ||
  fail "the campaign failed: $(tail -n 5 "$WORK/campaign.log")"
cat "$out/results.tsv"
[ "$(wc -l <"$out/results.tsv")" -eq 2 ] || fail "expected the header and one run"
row=$(tail -n 1 "$out/results.tsv")
field() { echo "$row" | cut -f "$1"; }
{ [ "$(field 1)" = grid ] && [ "$(field 3)" = 5 ] && [ "$(field 4)" = 0 ]; } || fail "not the planned run: $row"
[ "$(field 6)" = 2 ] || fail "right diagnoses: $(field 6), expected 2"
[ "$(field 7)" = 0 ] || fail "false diagnoses: $(field 7)"
[ "$(field 8)" = 0 ] || fail "communication alarms: $(field 8)"
head -n 1 "$out/results.tsv" | cut -f 19,20 | grep -qx $'burst_ms\tmissed' || fail "results.tsv lacks burst_ms and missed"
{ [ "$(field 19)" = 0 ] && [ "$(field 20)" = 0 ]; } || fail "fade $(field 19) ms, missed $(field 20): expected 0 and 0"
{ [ "$(field 15)" -ge 9 ] && [ "$(field 15)" = "$(field 16)" ]; } ||
  fail "alarm changes published $(field 15), stored $(field 16)"
# The history the row was computed from holds the two diagnoses.
WORK_HISTORY=$(ls -d "$out"/runs/00-*)
grep -c '"event":"diagnosis"' "$WORK_HISTORY/history.jsonl" | grep -qx 2 || fail "history without the 2 diagnoses"
for p in diagnoses latency frames delivery; do
  grep -q "<svg" "$out/$p.svg" || fail "no plot $p.svg"
done
# loss 5, fade 0, delay 0, clock 0, the default seed, 2 right, 0 missed.
grep -q "| loss × delay | 5 | 0 | 0 | 0 | default | 2 | 0 |" "$out/table.md" || fail "the table lacks the run: $(cat "$out/table.md")"
# The lab is gone.
ip netns list | grep -q "^camp$DOMAIN-" && fail "the campaign's lab was left behind"
log "ok"
