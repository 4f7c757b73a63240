#!/usr/bin/env bash
# make-pki.sh: the DDS Security material of an ARL deployment (DDS-Security 1.1 builtin plugins:
# PKI-DH authentication, signed governance and permissions, AES-GCM), made with Debian's openssl.
#
#   deploy/security/make-pki.sh [options] OUT_DIR ROLE...
#
# ROLE is reward, policy, status, worker-N or expert-NAME (NAME: the --expert-id it rates as).
# Running it again on the same OUT_DIR reuses the CA and adds (or re-issues) the roles named.
#
# Layout (docs/DEPLOY.md "DDS Security"):
#   OUT_DIR/ca/            the CA's private workspace: ca.key (0600), index, serials. Keep it
#                          off the robots' network; it is only needed to issue identities.
#   OUT_DIR/ca.pem         the CA certificate (identity CA and permissions CA)
#   OUT_DIR/governance.smime   the domain rules, signed by the CA
#   OUT_DIR/ROLE/          what one process needs, and all it needs: `--security OUT_DIR/ROLE`
#       ca.pem governance.smime   (copies: public)
#       cert.pem                  its identity (subject CN=ROLE,O=ARL)
#       key.pem                   its private key (0600)
#       permissions.xml/.smime    its grant, signed by the CA
#
# Options (mostly for tests of the refusals):
#   --days N                 identity validity (default 365)
#   --expired                the roles' certificates ended in 2021
#   --not-yet-valid          the roles' certificates start in 2099
#   --sign-permissions-with OTHER_OUT   sign the roles' permissions with the CA of OTHER_OUT
#   --org NAME               O= of every subject (default ARL)
set -euo pipefail

usage() { sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
die() { echo "make-pki.sh: $*" >&2; exit 2; }

days=365
start="" end=""
perm_signer=""
org=ARL
while [[ $# -gt 0 && $1 == --* ]]; do
  case $1 in
    --days) days=$2; shift 2 ;;
    --expired) start=20200101000000Z end=20210101000000Z; shift ;;
    --not-yet-valid) start=20990101000000Z end=20991231000000Z; shift ;;
    --sign-permissions-with) perm_signer=$2; shift 2 ;;
    --org) org=$2; shift 2 ;;
    -h|--help) usage ;;
    *) die "unknown option $1" ;;
  esac
done
[[ $# -ge 1 ]] || usage
out=$1; shift
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
umask 077
mkdir -p "$out/ca"
out=$(cd "$out" && pwd)
ca=$out/ca

# --- The CA --------------------------------------------------------------------------------
# basicConstraints is explicit: an OpenSSL >= 3.2 `req -x509` without it can make a non-CA
# certificate that Fast DDS refuses with "Error '79' verifying CA certificate". keyUsage is left
# out on purpose: restricted to keyCertSign,cRLSign the S/MIME signatures on governance and
# permissions no longer verify and Fast DDS says only "initialization error".
cat >"$ca/ca.cnf" <<CNF
[ ca ]
default_ca = CA_default
[ CA_default ]
dir = $ca
database = \$dir/index.txt
serial = \$dir/serial
new_certs_dir = \$dir/issued
default_md = sha256
policy = policy_any
unique_subject = no
copy_extensions = none
x509_extensions = identity_ext
[ policy_any ]
organizationName = supplied
commonName = supplied
[ identity_ext ]
basicConstraints = critical,CA:false
keyUsage = critical,digitalSignature,keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
CNF
if [[ ! -f $ca/ca.key ]]; then
  mkdir -p "$ca/issued"
  : >"$ca/index.txt"
  openssl rand -hex 16 >"$ca/serial"
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca/ca.key" 2>/dev/null
  openssl req -new -x509 -sha256 -days 3650 -key "$ca/ca.key" -out "$out/ca.pem" \
    -subj "/O=$org/CN=ARL DDS CA $(basename "$out")" \
    -addext "basicConstraints=critical,CA:true" \
    -addext "subjectKeyIdentifier=hash" 2>/dev/null
  chmod 0600 "$ca/ca.key"
  chmod 0644 "$out/ca.pem"
  echo "make-pki.sh: new CA $out/ca.pem" >&2
fi

smime_sign() {  # IN OUT SIGNER_DIR
  openssl smime -sign -in "$1" -text -out "$2" -signer "$3/ca.pem" -inkey "$3/ca/ca.key" \
    -md sha256
}

# --- Governance: only authenticated participants, join access control, everything encrypted --
cat >"$out/governance.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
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
XML
smime_sign "$out/governance.xml" "$out/governance.smime" "$out"
chmod 0644 "$out/governance.xml" "$out/governance.smime"

# --- Per-role grants (topic names: services/common/dds/topics.h) ----------------------------
# Each role publishes and subscribes exactly what its processes use; anything else is denied.
# EmergencyStop may be sent by the policy service, experts and the operator (`arl estop`, role
# status); every worker (sim or hardware bridge) listens to it. Experts publish and read each
# other's QueryClaims (who is looking at which query). Demonstrations go through the policy
# service: experts write DemonstrationRequests and read Demonstrations, never RolloutRequests.
grant_topics() {  # ROLE -> "publish topics|subscribe topics"
  case $1 in
    reward) echo "arl/reward_reply arl/reward_query arl/rating_ack arl/model_status arl/experiment_holder|arl/reward_request arl/expert_rating arl/experiment_status arl/experiment_holder" ;;
    policy) echo "arl/rollout_request arl/reward_request arl/experiment_status arl/emergency_stop arl/demonstration arl/experiment_holder|arl/worker_status arl/rollout_result arl/reward_reply arl/model_status arl/demonstration_request arl/experiment_holder" ;;
    worker-*) echo "arl/worker_status arl/rollout_result|arl/rollout_request arl/emergency_stop" ;;
    expert-*) echo "arl/expert_rating arl/emergency_stop arl/query_claim arl/demonstration_request|arl/reward_query arl/rating_ack arl/experiment_status arl/query_claim arl/demonstration" ;;
    status) echo "arl/emergency_stop|arl/experiment_status arl/model_status arl/worker_status" ;;
    *) return 1 ;;
  esac
}
topics_xml() {
  local t
  echo "          <topics>"
  for t in $1; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
}

signer=$out
if [[ -n $perm_signer ]]; then
  signer=$(cd "$perm_signer" && pwd)
  [[ -f $signer/ca/ca.key ]] || die "--sign-permissions-with $perm_signer: no CA there (ca/ca.key)"
fi

for role in "$@"; do
  grants=$(grant_topics "$role") ||
    die "role '$role': use reward, policy, status, worker-N or expert-NAME"
  [[ $role =~ ^[A-Za-z0-9._-]{1,64}$ ]] || die "role '$role': only [A-Za-z0-9._-], at most 64"
  dir=$out/$role
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem" 2>/dev/null
  chmod 0600 "$dir/key.pem"
  openssl req -new -sha256 -key "$dir/key.pem" -out "$dir/req.pem" -subj "/O=$org/CN=$role"
  dates=(-days "$days")
  [[ -n $start ]] && dates=(-startdate "$start" -enddate "$end")
  openssl ca -batch -config "$ca/ca.cnf" -cert "$out/ca.pem" -keyfile "$ca/ca.key" \
    "${dates[@]}" -in "$dir/req.pem" -out "$dir/cert.pem" -notext 2>/dev/null ||
    die "openssl ca failed for $role"
  rm -f "$dir/req.pem"
  # Fast DDS compares the grant's subject with the certificate's in RFC 2253 form and order.
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  not_before=$(date -u -d "$(openssl x509 -in "$dir/cert.pem" -noout -startdate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "$(openssl x509 -in "$dir/cert.pem" -noout -enddate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
$(topics_xml "${grants%%|*}")
        </publish>
        <subscribe>
$(topics_xml "${grants#*|}")
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } >"$dir/permissions.xml"
  smime_sign "$dir/permissions.xml" "$dir/permissions.smime" "$signer"
  cp "$out/ca.pem" "$out/governance.smime" "$dir/"
  chmod 0644 "$dir/cert.pem" "$dir/permissions.xml" "$dir/permissions.smime" "$dir/ca.pem" \
    "$dir/governance.smime"
  chmod 0755 "$dir"
  echo "make-pki.sh: $dir ($subject)" >&2
done
