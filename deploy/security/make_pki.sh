#!/usr/bin/env bash
# Creates or renews the DDS Security PKI of one platoon (a test PKI: a CA on this machine).
# See docs/SECURITY.md. Nothing here is secret until it runs: keys are made in the output
# folder (mode 0600), which is not in the repository (default out/security).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=pki_lib.sh
source "$here/pki_lib.sh"

usage() {
  cat <<'EOF'
usage: deploy/security/make_pki.sh [--out DIR] [--platoon P] [--vehicles N] [--console NAME]...
                                   [--days D] [--new-ca] [--bench]
Makes (or renews) in DIR (default out/security):
  ca.pem, ca.key                 the CA that signs identities and documents (kept on renewal)
  identities/NAME/{cert,key}.pem one identity per service instance:
                                 p<P>_vehicle_<V> for V in 0..N-1, p<P>_monitor, and
                                 console_<NAME> for each --console (default: one, console_main)
  governance.p7s, permissions.p7s signed with openssl smime -sign -text
Run it again to renew every certificate and document with the same CA (add vehicles or
consoles the same way); --new-ca replaces the CA too (every service needs the new folder).
Options:
  --out DIR       output folder (default out/security)
  --platoon P     platoon id (default 0)
  --vehicles N    vehicles in the platoon (default 3, as the paper's scenarios)
  --console NAME  a console identity console_NAME (repeatable; default main)
  --days D        validity of certificates and grants in days (default 365)
  --new-ca        make a new CA even if DIR has one
  --bench         also bench_relay and bench_measure (benchmarks/latency_harness.sh --secure)
EOF
}

out=out/security platoon=0 vehicles=3 days=365 new_ca=0 consoles=() bench=0
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift ;;
    --platoon) platoon=$2; shift ;;
    --vehicles) vehicles=$2; shift ;;
    --console) consoles+=("$2"); shift ;;
    --days) days=$2; shift ;;
    --new-ca) new_ca=1 ;;
    --bench) bench=1 ;;
    -h | --help) usage; exit 0 ;;
    *) usage >&2; pki_die "unknown option $1" ;;
  esac
  shift
done
for n in "$platoon" "$vehicles" "$days"; do
  [[ "$n" =~ ^[0-9]+$ ]] || pki_die "--platoon, --vehicles and --days take whole numbers (got '$n')"
done
{ [ "$vehicles" -ge 1 ] && [ "$vehicles" -le 200 ]; } || pki_die "--vehicles must be within 1..200"
[ "$days" -ge 1 ] || pki_die "--days must be ≥ 1"
[ ${#consoles[@]} -gt 0 ] || consoles=(main)
for c in "${consoles[@]}"; do
  [[ "$c" =~ ^[A-Za-z0-9_-]{1,32}$ ]] || pki_die "--console '$c': letters, digits, _ and - only"
done
command -v openssl >/dev/null || pki_die "openssl is missing (apt-get install openssl)"

mkdir -p "$out/identities"
chmod 700 "$out"
if [ "$new_ca" = 1 ] || [ ! -s "$out/ca.pem" ] || [ ! -s "$out/ca.key" ]; then
  pki_make_ca "$out" "$((days * 2))"
  echo "make_pki: new CA $out/ca.pem"
else
  echo "make_pki: keeping the CA $out/ca.pem (--new-ca replaces it)"
fi

from=$(pki_stamp -1) to=$(pki_stamp "$days")
grants=()
add_identity() { # ROLE NAME [VEHICLE]
  local role=$1 name=$2 vehicle=${3:-0}
  rm -rf "${out:?}/identities/$name"
  pki_make_identity "$out" "$out/identities/$name" "$name" "$days"
  grants+=("$(pki_role_grant "$role" "$name" "$platoon" "$vehicles" "$vehicle" "$from" "$to")")
}
for ((v = 0; v < vehicles; v++)); do add_identity vehicle "p${platoon}_vehicle_$v" "$v"; done
add_identity monitor "p${platoon}_monitor"
for c in "${consoles[@]}"; do add_identity console "console_$c"; done
if [ "$bench" = 1 ]; then
  add_identity bench bench_relay
  add_identity bench bench_measure
fi

pki_governance >"$out/governance.xml"
pki_permissions "${grants[@]}" >"$out/permissions.xml"
pki_sign "$out" "$out/governance.xml" "$out/governance.p7s"
pki_sign "$out" "$out/permissions.xml" "$out/permissions.p7s"
echo "make_pki: ${#grants[@]} identities in $out/identities" \
  "(valid until $to UTC), governance.p7s and permissions.p7s signed"
