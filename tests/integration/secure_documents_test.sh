#!/usr/bin/env bash
# Bad DDS Security documents: each service (vehicle agent, monitor, console) refuses to start
# with exit status 2 and a message naming the file and the reason, before Fast DDS (which says
# "initialization error" at best) is asked: missing, empty, unsigned, signed without -text,
# signed by another CA, an expired certificate, one from another CA, a key that is not the
# certificate's, permissions not yet valid or expired, a subject not granted.
source "$(dirname "$0")/lib.sh"
# shellcheck source=../../deploy/security/pki_lib.sh
source "$SRC/deploy/security/pki_lib.sh"

GOOD=$WORK/good
"$SRC/deploy/security/make_pki.sh" --out "$GOOD" --days 2 >/dev/null
OTHER=$WORK/other
pki_make_ca "$OTHER" 2 "another CA"
SCENARIO=$SRC/deploy/scenarios/paper_c.yaml
IDENTITIES=(p0_vehicle_1 p0_monitor console_main)

# run_service SERVICE DIR [ARGS...]: the service with --secure DIR; output in $WORK/out.txt.
run_service() {
  local service=$1 dir=$2
  shift 2
  local cmd
  case "$service" in
    agent) cmd=("$BIN/vehicle_agent" --scenario "$SCENARIO" --vehicle 1) ;;
    monitor) cmd=("$BIN/rsu_monitor" --scenario "$SCENARIO") ;;
    console) cmd=("$BIN/host_console" --db "$WORK/console.sqlite" --no-web --exit-after 1) ;;
  esac
  local rc=0
  timeout 30 "${cmd[@]}" "${DDS_ARGS[@]}" --secure "$dir" "$@" >"$WORK/out.txt" 2>&1 || rc=$?
  return $rc
}

# expect_refused CASE DIR FILE REASON [ARGS...]: every service exits 2 naming FILE and REASON.
CASES=0
expect_refused() {
  local name=$1 dir=$2 file=$3 reason=$4
  shift 4
  local s rc
  for s in agent monitor console; do
    rc=0
    run_service "$s" "$dir" "$@" || rc=$?
    [ $rc -eq 2 ] || fail "$name: $s exited $rc, not 2: $(cat "$WORK/out.txt")"
    grep -F "$file" "$WORK/out.txt" | grep -qF -- "$reason" ||
      fail "$name: $s did not say '$file … $reason': $(cat "$WORK/out.txt")"
  done
  log "$name: refused by all three ($(grep -m1 -o 'security: .*' "$WORK/out.txt"))"
  CASES=$((CASES + 1))
}

# variant NAME: a copy of the good PKI to break.
variant() {
  rm -rf "${WORK:?}/$1"
  cp -a "$GOOD" "$WORK/$1"
  echo "$WORK/$1"
}

# The good PKI is accepted (each service gets past the check; the console runs its second).
run_service console "$GOOD" || fail "the console refused the good PKI: $(cat "$WORK/out.txt")"
grep -q "security: identity console_main (CN=console_main,O=platoon-fdi,C=DE)" "$WORK/out.txt" ||
  fail "the console did not report its identity: $(cat "$WORK/out.txt")"

expect_refused "no PKI folder" "$WORK/nowhere" "$WORK/nowhere" "is not a folder"

d=$(variant missing)
rm "$d/permissions.p7s"
expect_refused "missing permissions" "$d" permissions.p7s "cannot read it (No such file or directory)"

d=$(variant unknown_identity)
expect_refused "unknown identity" "$d" identities/nobody/cert.pem "cannot read it" --identity nobody

d=$(variant empty)
: >"$d/governance.p7s"
expect_refused "empty governance" "$d" governance.p7s "is empty"

d=$(variant unsigned)
cp "$d/permissions.xml" "$d/permissions.p7s"
expect_refused "unsigned permissions" "$d" permissions.p7s "is not an S/MIME signed document"

d=$(variant no_text)
openssl smime -sign -in "$d/governance.xml" -out "$d/governance.p7s" -signer "$d/ca.pem" \
  -inkey "$d/ca.key" 2>/dev/null
expect_refused "signed without -text" "$d" governance.p7s "was signed without -text"

d=$(variant other_ca_documents)
pki_sign "$OTHER" "$d/permissions.xml" "$d/permissions.p7s"
expect_refused "permissions signed by another CA" "$d" permissions.p7s \
  "its signature does not verify against the CA"

d=$(variant expired_certificate)
for id in "${IDENTITIES[@]}"; do
  pki_make_identity "$d" "$d/identities/$id" "$id" 1 "$(date -u -d '-3 days' +%Y%m%d%H%M%SZ)"
done
expect_refused "expired certificate" "$d" cert.pem "expired on"

d=$(variant other_ca_certificate)
for id in "${IDENTITIES[@]}"; do pki_make_identity "$OTHER" "$d/identities/$id" "$id" 2; done
expect_refused "certificate of another CA (same subject)" "$d" cert.pem \
  "is not issued by the identity CA"

d=$(variant foreign_key)
for id in "${IDENTITIES[@]}"; do cp "$d/identities/p0_vehicle_0/key.pem" "$d/identities/$id/"; done
expect_refused "key of another identity" "$d" key.pem "is not the key of"

# Permissions documents with other validity or grants, signed by the right CA.
permissions_of() { # DIR FROM TO NAMES...: grants for NAMES with that validity, signed
  local dir=$1 from=$2 to=$3 grants=() n
  shift 3
  for n in "$@"; do
    case "$n" in
      p0_vehicle_*) grants+=("$(pki_role_grant vehicle "$n" 0 3 "${n##*_}" "$from" "$to")") ;;
      p0_monitor) grants+=("$(pki_role_grant monitor "$n" 0 3 0 "$from" "$to")") ;;
      *) grants+=("$(pki_role_grant console "$n" 0 3 0 "$from" "$to")") ;;
    esac
  done
  pki_permissions "${grants[@]}" >"$dir/permissions.xml"
  pki_sign "$dir" "$dir/permissions.xml" "$dir/permissions.p7s"
}
d=$(variant not_yet_valid)
permissions_of "$d" "$(pki_stamp 1)" "$(pki_stamp 2)" "${IDENTITIES[@]}"
expect_refused "permissions not yet valid" "$d" permissions.p7s "is not valid before"

d=$(variant expired_permissions)
permissions_of "$d" "$(pki_stamp -3)" "$(pki_stamp -1)" "${IDENTITIES[@]}"
expect_refused "permissions expired" "$d" permissions.p7s "expired on"

d=$(variant not_granted)
permissions_of "$d" "$(pki_stamp -1)" "$(pki_stamp 1)" p0_vehicle_0
expect_refused "subject not granted" "$d" permissions.p7s "grants nothing to CN="

log "$CASES cases refused by every service"

# The good PKI over multicast discovery is warned of (Fast DDS 2.9.1's SecurityManager race,
# docs/SECURITY.md); over unicast discovery (--peers) it is not; a bad peer address exits 2.
timeout 20 "$BIN/dds_spy" --duration 0.5 "${DDS_ARGS[@]}" --secure "$GOOD" --identity p0_monitor >"$WORK/multicast.txt" 2>&1 ||
  fail "a secure dds_spy failed: $(tail -3 "$WORK/multicast.txt")"
grep -q "security: its discovery announces to the multicast group" "$WORK/multicast.txt" ||
  fail "no warning of multicast discovery under security: $(tail -3 "$WORK/multicast.txt")"
timeout 20 "$BIN/dds_spy" --duration 0.5 "${DDS_ARGS[@]}" --secure "$GOOD" --identity p0_monitor --peers 127.0.0.1 \
  >"$WORK/unicast.txt" 2>&1 || fail "a secure dds_spy with --peers failed: $(tail -3 "$WORK/unicast.txt")"
if grep -q "multicast group" "$WORK/unicast.txt"; then fail "warned of multicast discovery with --peers"; fi
rc=0
timeout 20 "$BIN/rsu_monitor" --scenario "$SRC/deploy/scenarios/paper_c.yaml" "${DDS_ARGS[@]}" \
  --peers 127.0.0.1,10.0.0.300 >"$WORK/bad_peer.txt" 2>&1 || rc=$?
{ [ $rc -eq 2 ] && grep -q "'10.0.0.300' is not an IPv4 address" "$WORK/bad_peer.txt"; } ||
  fail "a bad --peers address: status $rc, $(tail -2 "$WORK/bad_peer.txt")"
log "multicast discovery under security warned of; --peers not; a bad peer refused"
log "ok"
