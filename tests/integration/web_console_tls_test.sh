#!/usr/bin/env bash
# The web console beyond loopback: HTTPS and an operator login. Operator accounts
# made with `host_console user add` (mode 0600; a duplicate, an empty password and a file open
# to others refused), a throwaway self-signed certificate made with openssl; the console
# refuses 0.0.0.0 without TLS or without accounts, and a key that is not the certificate's
# (exit 2, saying what is missing), and takes 0.0.0.0 with both. Then scenario C at time-scale
# 3 with the console on 127.0.0.1 over HTTPS with the login, in headless chromium
# (tests/web/console_tls_e2e.mjs): no page or API without a session, a wrong password refused,
# the login's cookie flags, the first alarm acknowledged from the page as the logged-in
# operator (on the page and in SQLite), logout ending the session. Plain HTTP on the TLS port
# gets no HTTP answer. Screenshots: $FDI_ARTIFACTS_DIR (default build/artifacts/web_console).
source "$(dirname "$0")/lib.sh"

command -v openssl >/dev/null || fail "openssl is not installed (deploy/setup.sh)"
command -v curl >/dev/null || fail "curl is not installed (deploy/setup.sh)"
require_browser
artifacts=$ARTIFACTS
HC=$BIN/host_console

# expect_exit CODE PATTERN NAME CMD...: CMD exits CODE and its output matches PATTERN.
expect_exit() {
  local want=$1 pattern=$2 name=$3 rc=0
  shift 3
  "$@" >"$WORK/$name.log" 2>&1 </dev/null || rc=$?
  [ "$rc" -eq "$want" ] || fail "$name: exit $rc, expected $want: $(cat "$WORK/$name.log")"
  grep -qE -- "$pattern" "$WORK/$name.log" || fail "$name: no '$pattern' in: $(cat "$WORK/$name.log")"
  log "$name: exit $rc, '$(grep -oE -- "$pattern" "$WORK/$name.log" | head -n 1)'"
}

# --- the operator accounts ---
users=$WORK/users
password='correct horse battery'
printf '%s\n' "$password" | "$HC" user add alice --users "$users" >"$WORK/user_add.log" 2>&1 ||
  fail "user add alice: $(cat "$WORK/user_add.log")"
[ "$(stat -c %a "$users")" = 600 ] || fail "the accounts file has mode $(stat -c %a "$users")"
# shellcheck disable=SC2016  # a regular expression: \$ is a literal $
grep -qE '^alice:scrypt\$32768\$8\$1\$[A-Za-z0-9+/=]+\$[A-Za-z0-9+/=]+$' "$users" ||
  fail "the accounts file: $(cat "$users")"
grep -q "$password" "$users" && fail "the password is in the accounts file"
printf 'bob-pw\n' | "$HC" user add bob --users "$users" >/dev/null 2>&1 || fail "user add bob"
[ "$("$HC" user list --users "$users" | tr '\n' ' ')" = "alice bob " ] || fail "user list"
printf 'x\n' >"$WORK/x.pw"
expect_exit 2 "already has an account" user_add_duplicate \
  bash -c "'$HC' user add alice --users '$users' <'$WORK/x.pw'"
expect_exit 2 "password is empty" user_add_empty \
  bash -c "printf '\n' | '$HC' user add carol --users '$users'"
expect_exit 2 "no ':' allowed" user_add_colon \
  bash -c "'$HC' user add 'a:b' --users '$users' <'$WORK/x.pw'"
"$HC" user remove bob --users "$users" >/dev/null || fail "user remove bob"
[ "$("$HC" user list --users "$users")" = alice ] || fail "user list after remove"
expect_exit 2 "no operator account 'bob'" user_remove_unknown "$HC" user remove bob --users "$users"
chmod 644 "$users"
expect_exit 2 "open to group or others.*chmod 600" user_list_mode "$HC" user list --users "$users"
chmod 600 "$users"

# --- a throwaway certificate, and one that is not its key's ---
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 2 -subj /CN=localhost \
  -addext "subjectAltName=DNS:localhost,IP:127.0.0.1" -keyout "$WORK/key.pem" -out "$WORK/cert.pem" \
  >"$WORK/openssl.log" 2>&1 || fail "openssl req: $(cat "$WORK/openssl.log")"
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$WORK/other_key.pem" \
  >>"$WORK/openssl.log" 2>&1 || fail "openssl genpkey"
TLS=(--tls-cert "$WORK/cert.pem" --tls-key "$WORK/key.pem")

# --- refusals: exit 2 before DDS starts, saying what is missing ---
run_console() { "$HC" --db "$WORK/refused.sqlite" --http-port 0 --exit-after 3 "${DDS_ARGS[@]}" "$@"; }
expect_exit 2 "beyond loopback.*missing: TLS .*and a login" open_without_tls_or_login \
  run_console --http-address 0.0.0.0
expect_exit 2 "missing: a login \(--users FILE" open_without_login \
  run_console --http-address 0.0.0.0 "${TLS[@]}"
expect_exit 2 "missing: TLS \(--tls-cert FILE --tls-key FILE\)" open_without_tls \
  run_console --http-address 0.0.0.0 --users "$users"
expect_exit 2 "other_key.pem \(--tls-key\): the key does not match the certificate" mismatched_key \
  run_console --tls-cert "$WORK/cert.pem" --tls-key "$WORK/other_key.pem" --users "$users"
expect_exit 2 "absent.pem \(--tls-cert\): cannot read it" missing_cert \
  run_console --tls-cert "$WORK/absent.pem" --tls-key "$WORK/key.pem"

# --- 0.0.0.0 with TLS and the login: taken (listening on every address, HTTPS only) ---
start open_console "$HC" --db "$WORK/open.sqlite" --http-address 0.0.0.0 --http-port 0 "${TLS[@]}" \
  --users "$users" --exit-after 30 "${DDS_ARGS[@]}"
open_url=$(web_url open_console)
open_port=${open_url##*:}
open_port=${open_port%/}
[ "$open_url" = "https://0.0.0.0:$open_port/" ] || fail "the console on 0.0.0.0 says $open_url"
listening=$(ss -Hltn "sport = :$open_port" | awk '{print $4}')
[ "$listening" = "0.0.0.0:$open_port" ] || fail "the console on 0.0.0.0 listens on '$listening'"
code=$(curl -sk -o /dev/null -w '%{http_code}' "https://127.0.0.1:$open_port/api/state")
[ "$code" = 401 ] || fail "the console on 0.0.0.0 answered $code without a session"
kill -INT "${PID_OF[open_console]}"
wait_exit open_console 10
log "0.0.0.0 with TLS and a login: listening on $listening, 401 without a session"

# --- scenario C, the console on loopback over HTTPS with the login ---
db=$WORK/alarms.sqlite
start console "$HC" --db "$db" --status-every 1 --http-port 0 "${TLS[@]}" --users "$users" \
  "${DDS_ARGS[@]}"
url=$(web_url console)
port=${url##*:}
port=${port%/}
[ "$url" = "https://127.0.0.1:$port/" ] || fail "the console says $url"
grep -q "login required" "$WORK/console.log" || fail "the console does not say a login is required"
log "web console at $url"

# Plain HTTP on the TLS port: the handshake fails, no HTTP answer (curl: empty reply / reset).
rc=0
plain=$(curl -s -o /dev/null -w '%{http_code}' --max-time 5 "http://127.0.0.1:$port/api/state") || rc=$?
{ [ "$rc" -ne 0 ] && [ "$plain" = 000 ]; } || fail "plain HTTP on the TLS port: curl exit $rc, HTTP $plain"
log "plain HTTP on the TLS port: no answer (curl exit $rc)"
# Not signed by anyone curl knows: refused unless told (-k) — it is the certificate made here.
curl -s -o /dev/null --max-time 5 "https://127.0.0.1:$port/" && fail "curl took a self-signed certificate"
code=$(curl -s -o /dev/null -w '%{http_code}' --cacert "$WORK/cert.pem" "https://127.0.0.1:$port/api/state")
[ "$code" = 401 ] || fail "GET /api/state without a session: $code"

start_platoon "$SRC/deploy/scenarios/paper_c.yaml" 3 60

node "$SRC/tests/web/console_tls_e2e.mjs" --url "$url" --db "$db" --host-console "$HC" \
  --user alice --password "$password" --artifacts "$artifacts" --timeout 40 \
  >"$WORK/browser.log" 2>&1 || { cat "$WORK/browser.log"; fail "the browser test failed"; }
cat "$WORK/browser.log"
acked=$(grep -o '"alarm_acked": "[^"]*"' "$WORK/browser.log" | cut -d'"' -f4)
[ -n "$acked" ] || fail "the browser test names no acknowledged alarm"
grep -q "ACK        $acked by alice (web)" "$WORK/console.log" || fail "the console did not print alice's ACK"
grep -q "'alice' logged in from 127.0.0.1" "$WORK/console.log" || fail "the console did not log the login"
grep -q "failed login of 'alice'" "$WORK/console.log" || fail "the console did not log the failed login"
[ -s "$artifacts/web_console_tls.png" ] || fail "no screenshot"
log "ok (screenshots in $artifacts)"
