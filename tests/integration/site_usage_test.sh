#!/usr/bin/env bash
# The inventory mode refuses bad input before it starts anything: deploy/run.sh --site and
# deploy/netlab.sh up --site exit with status 2 and say why (fdi_site's file:line: key: reason,
# or the launcher's own rule), and --help tells about --site.
source "$(dirname "$0")/lib.sh"
build=$(dirname "$BIN")
run=("$SRC/deploy/run.sh" --no-build --build-dir "$build")

# expect_bad_usage MESSAGE CMD...: CMD exits 2 and its stderr contains MESSAGE.
expect_bad_usage() {
  local message=$1 rc=0
  shift
  "$@" >"$WORK/out.txt" 2>"$WORK/err.txt" || rc=$?
  [ $rc -eq 2 ] || fail "exit status $rc, not 2, of: $* ($(cat "$WORK/err.txt"))"
  grep -qF -- "$message" "$WORK/err.txt" || fail "no '$message' in the error of $*: $(cat "$WORK/err.txt")"
  log "exit 2: $(head -n 1 "$WORK/err.txt")"
}

# The LAN example, its scenario path made absolute, with one line changed by sed.
lan() {
  sed -e "s#\.\./scenarios/#$SRC/deploy/scenarios/#" -e "$1" "$SRC/deploy/sites/example_lan.yaml" >"$WORK/$2"
  echo "$WORK/$2"
}

# A detector the monitor does not have, refused before anything starts.
expect_bad_usage "--detector takes adaptive, fixed, cusum, glr or lag_compensated, got 'magic'" \
  "${run[@]}" --detector magic

twice=$(lan 's/{agent: 2}/{agent: 1}/' twice.yaml)
# The line of the host that repeats vehicle 1 (car2's entry).
roles_line=$(grep -n 'name: car2' "$twice" | cut -d: -f1)
expect_bad_usage "$twice:$roles_line: hosts[3].roles: vehicle 1 is given twice (host car1 has it too)" \
  "${run[@]}" --site "$twice" --host car0
missing=$(lan 's/{agent: 2}/console/' missing.yaml)
expect_bad_usage "hosts: vehicle 2 of the scenario's 3 run on no host" "${run[@]}" --site "$missing" --host rsu
address=$(lan 's/192.168.10.12/192.168.10.11/' address.yaml)
expect_bad_usage "hosts[3].address: address 192.168.10.11 is given twice (host car1 has it too)" \
  "${run[@]}" --site "$address" --host rsu
server=$(lan 's/mode: multicast /mode: server /' server.yaml)
expect_bad_usage "discovery.server: mode server needs the server" "${run[@]}" --site "$server" --host rsu
unknown=$(lan 's/^site:/sites:/' unknown.yaml)
expect_bad_usage "sites: unknown key (expected one of: site, discovery, run, hosts)" \
  "${run[@]}" --site "$unknown" --host rsu

lan_ok=$SRC/deploy/sites/example_lan.yaml
ds_ok=$SRC/deploy/sites/example_discovery_server.yaml
expect_bad_usage "no host 'car9' in the site example-lan (hosts: rsu, car0, car1, car2)" \
  "${run[@]}" --site "$lan_ok" --host car9
expect_bad_usage "--site needs --host NAME" "${run[@]}" --site "$lan_ok"
expect_bad_usage "--site takes the scenario, time-scale, duration, profile and domain from the inventory" \
  "${run[@]}" --site "$lan_ok" --host car0 --time-scale 10
expect_bad_usage "s in the past" "${run[@]}" --site "$ds_ok" --host car0 --epoch $(($(date +%s%3N) - 60000))
expect_bad_usage "--epoch takes Unix milliseconds" "${run[@]}" --site "$ds_ok" --host car0 --epoch 1700000000
expect_bad_usage "no inventory file" "${run[@]}" --site "$WORK/none.yaml" --host car0

"$SRC/deploy/run.sh" --help >"$WORK/help.txt" || fail "run.sh --help failed"
grep -q -- "--site FILE --host NAME" "$WORK/help.txt" || fail "run.sh --help does not tell about --site"
grep -q -- "--epoch UNIX_MS" "$WORK/help.txt" || fail "run.sh --help does not tell about --epoch"

# The lab reads the same inventory and refuses it the same way (root only: namespaces).
if [ "$(id -u)" -eq 0 ] && command -v iptables >/dev/null 2>&1; then
  lab=bad$DOMAIN
  expect_bad_usage "vehicle 1 is given twice" "$SRC/deploy/netlab.sh" up --name "$lab" --site "$twice"
  if ip netns list | grep -q "^$lab-"; then fail "netlab made namespaces for a bad inventory"; fi
fi
