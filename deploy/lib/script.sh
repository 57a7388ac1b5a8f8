# shellcheck shell=bash
# What the deploy scripts and the integration tests (tests/integration/lib.sh) share: the usage
# printed from a script's header comment, bad usage (exit 2 with the reason), the checks of
# numbers given on the command line, and the lock of a free DDS domain. Source it; it defines
# functions and one constant only.

# usage: the header comment of the running script ($0), from its second line to the first line
# that is not a comment, without the leading "# ".
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }

# bad_usage MESSAGE...: "SCRIPT_NAME: MESSAGE" on stderr (followed by the usage when
# SCRIPT_USAGE_ON_ERROR=1), exit status 2. SCRIPT_NAME defaults to the script's file name.
bad_usage() {
  echo "${SCRIPT_NAME:-$(basename "$0" .sh)}: $*" >&2
  [ "${SCRIPT_USAGE_ON_ERROR:-0}" != 1 ] || usage >&2
  exit 2
}

# need OPTION ARGS...: bad usage unless OPTION is followed by a value (call with "$@").
need() { [ $# -ge 2 ] || bad_usage "$1 needs a value"; }

# is_number X: X is a decimal number >= 0 (digits, optionally a fraction: 3, 0.5).
is_number() { [[ $1 =~ ^[0-9]+([.][0-9]+)?$ ]]; }

# is_count X: X is a whole number >= 0.
is_count() { [[ $1 =~ ^[0-9]+$ ]]; }

# is_count_in X MIN MAX: X is a whole number in MIN..MAX.
is_count_in() { is_count "$1" && [ "$((10#$1))" -ge "$2" ] && [ "$((10#$1))" -le "$3" ]; }

# The DDS domains 100..230 are handed out under this folder: domain D is taken while
# $FDI_DOMAIN_LOCK_DIR/D exists, its pid file naming the process that holds it. The integration
# tests and deploy/soak.sh take theirs here, so that concurrent runs never hear each other.
FDI_DOMAIN_LOCK_DIR=/tmp/fdi-test-domains

# claim_free_domain: takes the first free domain of 100..230 for this shell ($$, also when called
# in a command substitution), freeing on the way those whose holder is dead, and prints it;
# status 1 if none is free.
claim_free_domain() {
  local d f holder
  mkdir -p "$FDI_DOMAIN_LOCK_DIR"
  for d in $(seq 100 230); do
    f=$FDI_DOMAIN_LOCK_DIR/$d
    holder=$(cat "$f/pid" 2>/dev/null || true)
    if [ -d "$f" ] && [ -n "$holder" ] && ! kill -0 "$holder" 2>/dev/null; then rm -rf "$f"; fi
    if mkdir "$f" 2>/dev/null; then
      echo $$ >"$f/pid"
      echo "$d"
      return 0
    fi
  done
  return 1
}

# release_domain D: gives domain D back (claimed by claim_free_domain).
release_domain() { rm -rf "${FDI_DOMAIN_LOCK_DIR:?}/$1"; }
