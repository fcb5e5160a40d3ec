#!/usr/bin/env bash
# Creates a DDS Security deployment for KVP into OUTDIR (deploy/security/README.md):
#   make-deployment.sh OUTDIR [--client NAME]... [--agent ROBOT:ROLE]... [--days N] [--domains MIN-MAX]
# writes, with openssl only:
#   OUTDIR/ca/              the deployment CA (identity CA and permissions CA): ca.pem, ca.key,
#                           and its revocation list crl.pem
#   OUTDIR/governance.p7s   the signed governance document (governance.xml is the readable copy)
#   OUTDIR/<identity>/      per identity: cert.pem, key.pem, permissions.xml, permissions.p7s
#   OUTDIR/<identity>.xml   the Cyclone DDS configuration of that identity (loopback, secured),
#                           for --dds-config / KVP_DDS_CONFIG
#   OUTDIR/identities.txt   one line per identity: identity prefix (idl/dds/origin.h), name,
#                           role, subject name; kvp-server reads it from $KVP_SECURITY_IDENTITIES
# Identities: server, simulator, scene (kvp-scene), monitor, agent-<robot>-<role> for each
# --agent (default: robotino1:base robotino1:arm lwr1:arm lwr1:force), client-<name> for each
# --client (default: alice bob).
# Every run creates a new CA: two deployments never accept each other's participants.
# Revoking one identity (a lost robot): deploy/security/revoke.sh OUTDIR IDENTITY; rotation:
# deploy/security/README.md, "Rotation and revocation".
# OUTDIR holds private keys: it is created mode 700, and must never be committed.
set -euo pipefail

usage() { sed -n '2,16p' "$0" >&2; exit 2; }
[ $# -ge 1 ] || usage
out=$1
shift
clients=()
agents=()
days=365
domains="0-230"
while [ $# -gt 0 ]; do
  case $1 in
    --client) clients+=("$2"); shift 2 ;;
    --agent) agents+=("$2"); shift 2 ;;
    --days) days=$2; shift 2 ;;
    --domains) domains=$2; shift 2 ;;
    *) usage ;;
  esac
done
[ ${#clients[@]} -gt 0 ] || clients=(alice bob)
[ ${#agents[@]} -gt 0 ] || agents=(robotino1:base robotino1:arm lwr1:arm lwr1:force)
dmin=${domains%-*}
dmax=${domains#*-}

plugins=${KVP_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}
for lib in auth ac crypto; do
  [ -f "$plugins/libdds_security_$lib.so" ] ||
    { echo "no $plugins/libdds_security_$lib.so (package libddsc0debian)" >&2; exit 1; }
done

umask 077
mkdir -p "$out/ca"
out=$(cd "$out" && pwd)
# A tag unique to this deployment, in every subject name, so logs tell deployments apart.
tag=$(openssl rand -hex 4)
org="KVP deployment $tag"

# The CA: an EC P-256 key (the auth plugin accepts RSA-2048 and EC prime256v1; EC is faster to
# sign and verify during the handshake). It signs the identity certificates (identity CA) and
# the governance and permissions documents (permissions CA).
openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/ca.key"
openssl req -x509 -new -key "$out/ca/ca.key" -sha256 -days "$days" \
  -subj "/O=$org/CN=KVP CA" -out "$out/ca/ca.pem" 2>/dev/null

# The certificate revocation list every participant checks peers against (<CRL> below):
# empty now; revoke.sh adds to it. It is valid as long as the certificates (an expired CRL
# would make every handshake fail).
cat >"$out/ca/openssl.cnf" <<CNF
[ ca ]
default_ca = kvp
[ kvp ]
database = $out/ca/index.txt
default_md = sha256
default_crl_days = $days
CNF
: >"$out/ca/index.txt"
openssl ca -config "$out/ca/openssl.cnf" -keyfile "$out/ca/ca.key" -cert "$out/ca/ca.pem" \
  -gencrl -out "$out/ca/crl.pem" 2>/dev/null

sign() { # sign IN.xml OUT.p7s: S/MIME, as the access control plugin reads it
  openssl smime -sign -in "$1" -text -out "$2" -signer "$out/ca/ca.pem" -inkey "$out/ca/ca.key"
}

# Governance: every domain in range requires authenticated participants admitted by their
# permissions; discovery and liveliness are encrypted; every kvp topic is read- and
# write-access controlled, with payload and submessages encrypted.
cat >"$out/governance.xml" <<GOV
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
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
GOV
sign "$out/governance.xml" "$out/governance.p7s"

identity_prefix() { # identity_prefix CERT.pem -> the 12 hex digits idl/dds/origin.h describes
  local line off hl l digest b hb=128 out=""
  # The subject is the 4th SEQUENCE inside tbsCertificate (after algorithm, issuer, validity).
  line=$(openssl asn1parse -in "$1" | awk '/d=2 .*cons: SEQUENCE/ {n++; if (n == 4) {print; exit}}')
  off=${line%%:*}
  off=${off// /}
  hl=$(sed -E 's/.*hl= *([0-9]+).*/\1/' <<<"$line")
  l=$(sed -E 's/.*l= *([0-9]+) cons.*/\1/' <<<"$line")
  digest=$(openssl x509 -in "$1" -outform DER | tail -c +$((off + 1)) | head -c $((hl + l)) |
    openssl dgst -sha256 -binary | od -An -tu1 -N6)
  for b in $digest; do
    out+=$(printf '%02x' $((hb | (b >> 1))))
    hb=$(((b << 7) & 255))
  done
  echo "$out"
}

topics() { # topics NAME... -> <topic> elements of rt/kvp/NAME
  for t in "$@"; do printf '          <topic>rt/kvp/%s</topic>\n' "$t"; done
}

: >"$out/identities.txt"
# identity NAME ROLE "PUBLISHED TOPICS" "SUBSCRIBED TOPICS"
identity() {
  local name=$1 role=$2 pub=$3 sub=$4 dir="$out/$1"
  local subject="CN=$name,O=$org"
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "/O=$org/CN=$name" -out "$dir/cert.csr" 2>/dev/null
  printf 'basicConstraints=CA:FALSE\nkeyUsage=digitalSignature,keyAgreement\n' >"$dir/ext.cnf"
  openssl x509 -req -in "$dir/cert.csr" -CA "$out/ca/ca.pem" -CAkey "$out/ca/ca.key" \
    -CAcreateserial -sha256 -days "$days" -extfile "$dir/ext.cnf" -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr" "$dir/ext.cnf"
  local not_before not_after
  not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  # shellcheck disable=SC2086  # word splitting of the topic lists is intended
  cat >"$dir/permissions.xml" <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
$( [ -z "$pub" ] || { echo "        <publish><topics>"; topics $pub; echo "        </topics></publish>"; } )
$( [ -z "$sub" ] || { echo "        <subscribe><topics>"; topics $sub; echo "        </topics></subscribe>"; } )
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
PERM
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  # The loopback configuration of deploy/cyclonedds/loopback.xml plus the security plugins.
  cat >"$out/$name.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- KVP identity "$name" ($role) of $org: loopback only, DDS Security on. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers>
    </Discovery>
    <Security>
      <Authentication>
        <Library path="$plugins/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:$out/ca/ca.pem</IdentityCA>
        <IdentityCertificate>file:$dir/cert.pem</IdentityCertificate>
        <PrivateKey>file:$dir/key.pem</PrivateKey>
        <CRL>file:$out/ca/crl.pem</CRL>
      </Authentication>
      <AccessControl>
        <Library path="$plugins/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:$out/ca/ca.pem</PermissionsCA>
        <Governance>file:$out/governance.p7s</Governance>
        <Permissions>file:$dir/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="$plugins/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
XML
  printf '%s %s %s %s\n' "$(identity_prefix "$dir/cert.pem")" "$name" "$role" "$subject" >>"$out/identities.txt"
}

# The roles (deploy/security/README.md, "Roles"). Topic names without the rt/kvp/ prefix.
# A server announces itself (server_presence) and, as a standby, follows the active server's
# plans and statuses (server/README.md, "Standby servers").
identity server server "plan execution_status step_command server_presence" \
  "plan_request cancel world_state step_result agent_status server_presence plan execution_status"
# The simulator publishes the observable world and its truth, and reads the simulated agents'
# effects (WorldState "agent/<robot>/<role>").
identity simulator world-source "world_state" "world_state"
identity scene world-viewer "" "world_state"
identity monitor monitor "" "plan execution_status agent_status"
for a in "${agents[@]}"; do
  robot=${a%%:*}
  role=${a#*:}
  # world_state: the simulated backend reads the simulator's truth and reports its effects.
  identity "agent-$robot-$role" agent "step_result agent_status world_state" "step_command world_state"
done
for c in "${clients[@]}"; do
  identity "client-$c" client "plan_request cancel" "plan execution_status"
done
rm -f "$out/ca/ca.srl"
echo "deployment $tag in $out: $(wc -l <"$out/identities.txt") identities (identities.txt)"
