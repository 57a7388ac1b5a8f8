#!/usr/bin/env bash
# radio_figure.sh [--bin M] OUT_DIR TRACE...: a vehicle's loss against its distance to the RSU,
# set and measured, from the traces of the lab's radio (deploy/netlab.sh radio; each line a
# position of the vehicle: unix_s t_s s_m distance_m shadowing_db snr_db set_loss packets
# dropped). The positions are binned by distance (bins of M m, default 0.05); per bin:
#   OUT_DIR/loss.tsv  distance_m set_loss measured_loss datagrams lost binomial_sd
# (set: the mean of the model's loss over the bin's datagrams; measured: lost / datagrams;
# binomial_sd: √(Σ p(1−p)) / datagrams, the spread the measured loss has if the model holds),
# and OUT_DIR/loss.svg (gnuplot). Exit 2 for bad usage or a trace that is not one.
set -euo pipefail
# shellcheck source=script.sh
. "$(dirname "$0")/script.sh"
bin=0.05
case ${1:-} in -h|--help) usage; exit 0 ;; esac
if [ "${1:-}" = --bin ]; then
  if ! is_number "${2:-}" || ! awk -v b="$2" 'BEGIN { exit !(b > 0) }'; then
    bad_usage "--bin must be a number of m > 0, got '${2:-}'"
  fi
  bin=$2
  shift 2
fi
[ $# -ge 2 ] || bad_usage "give OUT_DIR and at least one TRACE"
out=$1
shift
for t in "$@"; do
  [ -f "$t" ] || bad_usage "no trace $t"
  head -n 1 "$t" | grep -q '^# unix_s t_s s_m distance_m' || bad_usage "$t is not a trace of the lab's radio (its first line)"
done
command -v gnuplot >/dev/null 2>&1 || { echo "radio_figure: needs gnuplot (deploy/setup.sh installs gnuplot-nox)" >&2; exit 1; }
mkdir -p "$out"
awk -v w="$bin" '!/^#/ && NF == 9 { k = int($4 / w); n[k] += $8; lost[k] += $9; set[k] += $7 * $8; var[k] += $8 * $7 * (1 - $7) }
  END { print "# distance_m set_loss measured_loss datagrams lost binomial_sd"
    for (k in n) if (n[k] > 0) printf "%.3f %.6f %.6f %d %d %.6f\n", (k + 0.5) * w, set[k] / n[k], lost[k] / n[k], n[k], lost[k], sqrt(var[k]) / n[k] | "sort -n" }' \
  "$@" >"$out/loss.tsv"
[ "$(grep -vc '^#' "$out/loss.tsv")" -gt 0 ] || { echo "radio_figure: the traces hold no datagram" >&2; exit 1; }
gnuplot -e "set terminal svg size 800,480 dynamic; set output '$out/loss.svg'; set key top left;
  set title 'Datagram loss against the distance to the RSU (set by the model, measured in the lab)';
  set xlabel 'distance [m]'; set ylabel 'loss'; set yrange [-0.05:1.05]; set grid;
  plot '$out/loss.tsv' using 1:2 with lines lw 2 title 'set (the model)',
       '' using 1:3:(2*\$6) with yerrorbars pt 7 ps 0.5 title 'measured (± 2 binomial σ)'"
echo "radio_figure: $out/loss.tsv, $out/loss.svg ($(grep -vc '^#' "$out/loss.tsv") bins of $bin m)"
