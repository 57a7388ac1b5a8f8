#!/usr/bin/env bash
# campaign_report DIR: the table (table.md) and plots (*.svg, gnuplot) of a campaign's
# results.tsv (deploy/lib/campaign.sh writes both; run it again on a kept DIR to redraw).
set -euo pipefail
dir=${1:?usage: campaign_report.sh DIR}
tsv=$dir/results.tsv
[ -f "$tsv" ] || { echo "campaign_report: no $tsv" >&2; exit 2; }

# The table: one row per run, grid runs first.
{
  [ -f "$dir/settings" ] && echo "Settings: $(cat "$dir/settings")." && echo
  echo "| run | loss % | fade ms | delay ms | clock offset ms | seed | right | missed | false (corrected) | comm. alarms | detection s | isolation s | sample→alarm p50 / p99 ms | frames incomplete | alarm changes stored / published |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  # Columns 18-20 (clock offset, fade, missed) are absent from the results of campaigns before
  # them: 0, 0, and "-".
  awk -F'\t' 'NR > 1 {
      run = ($1 == "grid") ? "loss × delay" : ($1 == "cut") ? "cut of the last vehicle " $2 " s" : "console partitioned " $2 " s"
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s (%s) | %s | %s | %s | %s / %s | %s / %s | %s / %s |\n",
        run, $3, ($19 == "" ? 0 : $19), $4, ($18 == "" ? 0 : $18), $5, $6, ($20 == "" ? "-" : $20), $7, $17, $8, $9, $10, $11, $12, $13, $14, $16, $15 }' "$tsv"
} >"$dir/table.md"

# Per delay (and clock offset and fade, when not 0), the grid runs by loss (mean over seeds):
# loss right false comm p50 p99 incomplete stored/published missed, in
# grid-delay-D[-clock-C][-fade-F].dat. A run without loss belongs to every fade's curve.
awk -F'\t' -v OFS='\t' 'FNR == NR { if (FNR > 1 && $1 == "grid" && $3 != 0 && $19 != "") b[$19] = 1; next }
    FNR > 1 && $1 == "grid" { if ($3 == 0 && length(b) > 0) { for (x in b) { $19 = x; print } } else print }' \
  "$tsv" "$tsv" |
  awk -F'\t' '$1 == "grid" {
    dc = $4 (($18 != "" && $18 != 0) ? "-clock-" $18 : "") (($19 != "" && $19 != 0) ? "-fade-" $19 : "")
    k = dc SUBSEP $3; d[dc] = 1; l[$3] = 1; c[k]++
    right[k] += $6; fals[k] += $7; comm[k] += $8; p50[k] += $11; p99[k] += $12; inc[k] += $13
    st[k] += ($15 > 0) ? 100 * $16 / $15 : 100; mis[k] += ($20 == "" ? 0 : $20) }
  END { for (dd in d) { f = dir "/grid-delay-" dd ".dat"; printf "" > f
      for (ll in l) { k = dd SUBSEP ll; if (!(k in c)) continue
        printf "%s %.2f %.2f %.2f %.1f %.1f %.1f %.1f %.2f\n", ll, right[k] / c[k], fals[k] / c[k], comm[k] / c[k],
          p50[k] / c[k], p99[k] / c[k], inc[k] / c[k], st[k] / c[k], mis[k] / c[k] | ("sort -n > " f) } } }' dir="$dir"

# "D" or "D-clock-C" per file.
delays=$(find "$dir" -maxdepth 1 -name 'grid-delay-*.dat' | sed -E 's/.*grid-delay-(.*)\.dat/\1/' | sort -n | tr '\n' ' ')
[ -n "$delays" ] || exit 0
plot_lines() {  # COLUMN TITLE_PREFIX
  local col=$1 first=1 d title c
  for d in $delays; do
    [ $first -eq 0 ] && printf ', '
    title="delay ${d%%-*} ms"
    [[ $d == *-clock-* ]] && { c=${d#*-clock-}; title+=", clock ${c%%-*} ms"; }
    [[ $d == *-fade-* ]] && title+=", fades ${d#*-fade-} ms"
    printf "'%s/grid-delay-%s.dat' using 1:%s with linespoints title '%s, %s'" "$dir" "$d" "$col" "$2" "$title"
    first=0
  done
}
common="set terminal svg size 720,420 font 'sans,12'; set grid; set key outside right; set xlabel 'mean loss into the impaired host [%]'"
gnuplot -e "$common; set output '$dir/diagnoses.svg'; set title 'Diagnoses vs loss (mean over seeds)'; set ylabel 'count'; set yrange [0:*]; plot $(plot_lines 2 right), $(plot_lines 9 missed), $(plot_lines 3 false), $(plot_lines 4 'comm. alarms')"
gnuplot -e "$common; set output '$dir/latency.svg'; set title 'Sample → alarm latency at the console'; set ylabel 'ms'; set yrange [0:*]; plot $(plot_lines 5 p50), $(plot_lines 6 p99)"
gnuplot -e "$common; set output '$dir/frames.svg'; set title 'Frames incomplete at the monitor'; set ylabel 'frames'; set yrange [0:*]; plot $(plot_lines 7 incomplete)"
gnuplot -e "$common; set output '$dir/delivery.svg'; set title 'Alarm changes stored by the console'; set ylabel '% of those published'; set yrange [0:105]; plot $(plot_lines 8 stored)"
