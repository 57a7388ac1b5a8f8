# shellcheck shell=bash
# The DDS Security test PKI of platoon-fdi, as shell functions (sourced by make_pki.sh and by the
# security tests, which also make outsiders with them). Needs openssl. Layout of a PKI folder:
#   ca.pem, ca.key               the CA: identity CA and permissions CA (keyUsage keyCertSign,
#                                cRLSign, digitalSignature: Fast DDS 2.9.1 refuses a permissions
#                                CA without digitalSignature, with no reason given)
#   governance.xml, .p7s         the domain rules, and that file signed by the CA
#   permissions.xml, .p7s        one grant per identity, signed by the CA
#   identities/NAME/cert.pem     NAME's certificate (subject CN=NAME,O=platoon-fdi,C=DE)
#   identities/NAME/key.pem      its private key (mode 0600)
# Documents are signed with `openssl smime -sign -text`: Fast DDS 2.9.1 fails without -text.

PKI_ORG=${PKI_ORG:-platoon-fdi}
PKI_COUNTRY=${PKI_COUNTRY:-DE}

pki_die() {
  echo "make_pki: $*" >&2
  exit 2
}

# The subject of identity NAME, RFC 2253 order (what <subject_name> must hold).
pki_subject() { echo "CN=$1,O=$PKI_ORG,C=$PKI_COUNTRY"; }
# The same subject in openssl's -subj form (most significant first).
pki_subj_arg() { echo "/C=$PKI_COUNTRY/O=$PKI_ORG/CN=$1"; }

# pki_make_ca DIR DAYS [CN]: a new CA key and self-signed certificate in DIR/ca.{key,pem}.
pki_make_ca() {
  local dir=$1 days=$2 cn=${3:-platoon-fdi CA}
  mkdir -p "$dir"
  (umask 077 && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
    -out "$dir/ca.key" 2>/dev/null) || pki_die "cannot make the CA key in $dir"
  openssl req -new -x509 -key "$dir/ca.key" -out "$dir/ca.pem" -days "$days" -sha256 \
    -subj "/C=$PKI_COUNTRY/O=$PKI_ORG/CN=$cn" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -addext "subjectKeyIdentifier=hash" 2>/dev/null || pki_die "cannot make the CA certificate in $dir"
}

# pki_make_identity CA_DIR OUT_DIR NAME DAYS [START]: NAME's key and certificate signed by the
# CA of CA_DIR, in OUT_DIR/{key,cert}.pem, valid DAYS days. START (YYYYMMDDHHMMSSZ, UTC)
# backdates or postdates the certificate (tests: an expired one).
pki_make_identity() {
  local ca=$1 out=$2 name=$3 days=$4 start=${5:-}
  mkdir -p "$out"
  (umask 077 && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
    -out "$out/key.pem" 2>/dev/null) || pki_die "cannot make the key of $name"
  chmod 600 "$out/key.pem"
  openssl req -new -key "$out/key.pem" -subj "$(pki_subj_arg "$name")" -out "$out/req.csr" \
    2>/dev/null || pki_die "cannot make the request of $name"
  local ext="$out/ext.cnf"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' \
    >"$ext"
  if [ -n "$start" ]; then
    # openssl ca is the tool that takes a start date: a throwaway database beside the request.
    local db="$out/.ca"
    mkdir -p "$db" && : >"$db/index.txt" && echo 01 >"$db/serial"
    cat >"$db/ca.cnf" <<EOF
[ca]
default_ca = c
[c]
database = $db/index.txt
serial = $db/serial
new_certs_dir = $db
default_md = sha256
policy = p
unique_subject = no
preserve = yes
[p]
countryName = optional
organizationName = optional
commonName = supplied
EOF
    # (-days counts from now in openssl ca: the end is given as a date too.)
    local end
    end=$(date -u -d "$(echo "$start" | sed -E 's/^(....)(..)(..)(..)(..)(..)Z$/\1-\2-\3 \4:\5:\6 UTC/') + $days days" +%Y%m%d%H%M%SZ)
    openssl ca -batch -config "$db/ca.cnf" -cert "$ca/ca.pem" -keyfile "$ca/ca.key" \
      -in "$out/req.csr" -out "$out/cert.pem" -startdate "$start" -enddate "$end" \
      -extfile "$ext" -notext >/dev/null 2>&1 || pki_die "cannot sign the certificate of $name"
    rm -rf "$db"
  else
    openssl x509 -req -in "$out/req.csr" -CA "$ca/ca.pem" -CAkey "$ca/ca.key" \
      -CAcreateserial -out "$out/cert.pem" -days "$days" -sha256 -extfile "$ext" 2>/dev/null ||
      pki_die "cannot sign the certificate of $name"
  fi
  rm -f "$out/req.csr" "$ext" "$ca/ca.srl"
}

# pki_sign CA_DIR IN OUT [extra smime flags]: IN signed by the CA as S/MIME with -text.
pki_sign() {
  local ca=$1 in=$2 out=$3
  shift 3
  openssl smime -sign -in "$in" -text -out "$out" -signer "$ca/ca.pem" -inkey "$ca/ca.key" "$@" \
    2>/dev/null || pki_die "cannot sign $in"
}

# pki_governance: the domain rules on stdout. Every domain: no unauthenticated participant, join
# access control, RTPS messages, discovery, liveliness, data and metadata encrypted, read and
# write access control on every topic.
pki_governance() {
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# The partition of vehicle V's samples and truth in platoon P (services/common topics.hpp).
pki_vehicle_partition() { echo "p$1_veh_$2"; }

# pki_rule PUBLISH_TOPICS PUBLISH_PARTITIONS SUBSCRIBE_TOPICS SUBSCRIBE_PARTITIONS: one
# allow_rule (space-separated lists; "-" for none; no partitions = the default partition).
# Fast DDS takes the first rule whose publish (subscribe) topics name the topic and checks the
# partitions against that rule only: topics with partitions get rules of their own.
pki_rule() {
  local section topics parts t p
  echo "      <allow_rule>"
  echo "        <domains><id_range><min>0</min><max>232</max></id_range></domains>"
  for section in publish subscribe; do
    if [ "$section" = publish ]; then topics=$1 parts=$2; else topics=$3 parts=$4; fi
    [ "$topics" = "-" ] && continue
    echo "        <$section>"
    echo -n "          <topics>"
    for t in $topics; do echo -n "<topic>$t</topic>"; done
    echo "</topics>"
    if [ "$parts" != "-" ]; then
      echo -n "          <partitions>"
      for p in $parts; do echo -n "<partition>$p</partition>"; done
      echo "</partitions>"
    fi
    echo "        </$section>"
  done
  echo "      </allow_rule>"
}

# pki_grant NAME NOT_BEFORE NOT_AFTER RULES...: one grant (rules from pki_rule), default DENY.
pki_grant() {
  local name=$1 from=$2 to=$3
  shift 3
  echo "    <grant name=\"$name\">"
  echo "      <subject_name>$(pki_subject "$name")</subject_name>"
  echo "      <validity><not_before>$from</not_before><not_after>$to</not_after></validity>"
  printf '%s\n' "$@"
  echo "      <default>DENY</default>"
  echo "    </grant>"
}

# pki_role_grant ROLE NAME PLATOON VEHICLES [VEHICLE] NOT_BEFORE NOT_AFTER: the grant of one
# service instance. Roles:
#   vehicle  publishes its own samples and truth (partition p<P>_veh_<V>) and the platoon's tick
#            0; reads its neighbours' truth, tick 0 announcements and fault commands; asks and
#            answers the platoon clock's exchanges (fdi/clock_request, fdi/clock_reply)
#   monitor  reads every vehicle's samples and truth (p<P>_veh_*) and the tick 0 announcements
#            (it refuses pieces ahead of the platoon's schedule); publishes alarms and status;
#            asks the agents for the platoon clock
#   console  reads alarms, status and acks; publishes acks and fault commands; asks the agents
#            for the platoon clock
#   bench    the latency harness (benchmarks/): its own bench/* topics, and reads alarms
pki_role_grant() {
  local role=$1 name=$2 platoon=$3 vehicles=$4 vehicle=$5 from=$6 to=$7
  case "$role" in
    vehicle)
      local own neighbours="" n
      own=$(pki_vehicle_partition "$platoon" "$vehicle")
      for n in $((vehicle - 1)) $((vehicle + 1)); do
        if [ "$n" -ge 0 ] && [ "$n" -lt "$vehicles" ]; then
          neighbours+="$(pki_vehicle_partition "$platoon" "$n") "
        fi
      done
      [ -n "$neighbours" ] || neighbours="-"
      pki_grant "$name" "$from" "$to" \
        "$(pki_rule "fdi/sensor_sample fdi/vehicle_truth" "$own" "fdi/vehicle_truth" "$neighbours")" \
        "$(pki_rule "fdi/platoon_start fdi/clock_request fdi/clock_reply" - "fdi/platoon_start fdi/fault_command fdi/clock_request fdi/clock_reply" -)"
      ;;
    monitor)
      pki_grant "$name" "$from" "$to" \
        "$(pki_rule - - "fdi/sensor_sample fdi/vehicle_truth" "p${platoon}_veh_*")" \
        "$(pki_rule "fdi/alarm fdi/fleet_status fdi/clock_request" - "fdi/platoon_start fdi/clock_reply" -)"
      ;;
    console)
      pki_grant "$name" "$from" "$to" \
        "$(pki_rule "fdi/alarm_ack fdi/fault_command fdi/clock_request" - "fdi/alarm fdi/fleet_status fdi/alarm_ack fdi/clock_reply" -)"
      ;;
    bench)
      pki_grant "$name" "$from" "$to" \
        "$(pki_rule "bench/relay_in bench/relay_out" - "bench/relay_in bench/relay_out fdi/alarm" -)"
      ;;
    *) pki_die "unknown role $role" ;;
  esac
}

# pki_permissions GRANTS...: the permissions document around the grants, on stdout.
pki_permissions() {
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
  echo '  <permissions>'
  printf '%s\n' "$@"
  echo '  </permissions>'
  echo '</dds>'
}

# Validity stamps of the permissions document (UTC, YYYY-MM-DDTHH:MM:SS), DAYS from now
# (negative: in the past).
pki_stamp() { date -u -d "$1 days" +%Y-%m-%dT%H:%M:%S; }
