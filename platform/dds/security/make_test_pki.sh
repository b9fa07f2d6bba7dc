#!/usr/bin/env bash
# Creates a TEST public-key infrastructure for DDS Security (platform/dds/docs/security.md): an identity CA, a
# permissions CA, one identity (ECDSA P-256 key + certificate) and one signed permissions document per RSMS
# participant role, and the signed governance document, in the layout `rsms CMD --secure DIR` reads.
# Test keys only: generated when the tests run (into a temporary or build folder), never committed.
#
#   platform/dds/security/make_test_pki.sh DIR [--fixtures] [--payload-only]
#
# DIR/identity_ca.cert.pem  DIR/permissions_ca.cert.pem  DIR/governance.p7s
# DIR/<role>.cert.pem  DIR/<role>.key.pem  DIR/<role>.permissions.p7s   for every role below
# DIR/ca/                   the two CA keys (a deployment copies DIR without ca/)
# --fixtures adds DIR/fixtures/ for the negative tests: an expired estimation certificate, one from another CA
# (rogue), permissions + governance for the pai identity that allow everything, signed by the rogue CA, and
# genuine estimation permissions whose grant has expired. --payload-only signs a governance that encrypts the
# samples (data protection) but not the RTPS messages and submessages around them: about half the latency cost.
set -euo pipefail

usage() { echo "usage: $0 DIR [--fixtures] [--payload-only]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
dir=$1
shift
fixtures=false
payload_only=false
for a in "$@"; do
  case $a in
    --fixtures) fixtures=true ;;
    --payload-only) payload_only=true ;;
    *) usage ;;
  esac
done
command -v openssl >/dev/null || { echo "$0: openssl not found (scripts/setup.sh installs it)" >&2; exit 1; }

here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$dir/ca"
dir=$(cd "$dir" && pwd)
ca="$dir/ca"
org="O=RSMS test PKI,C=DE"   # RFC 2253 order (most specific first): what Fast DDS compares with subject_name

# The roles and their topics. Topic names: platform/dds/topics.hpp. `run` is `rsms run` (all components in
# one process) and the latency tool's publisher; `replay` republishes recordings, into replay* partitions only.
roles=(acquisition estimation health pai recorder run replay)
declare -A publish subscribe partitions
publish[acquisition]="rsms/StereoCentroids rsms/HealthStatus"  # its own camera and trigger health
subscribe[acquisition]=""
publish[estimation]="rsms/BladeState rsms/RotorHarmonics rsms/RotorState"  # RotorState: the rotor-state component beside it
subscribe[estimation]="rsms/StereoCentroids"
publish[health]="rsms/HealthStatus"
subscribe[health]="rsms/StereoCentroids rsms/BladeState rsms/HealthStatus"  # the acquisition's own
publish[pai]=""
subscribe[pai]="rsms/BladeState rsms/RotorHarmonics rsms/RotorState rsms/HealthStatus rsms/SessionConfiguration"
publish[recorder]=""
subscribe[recorder]="rsms/*"
publish[run]="rsms/StereoCentroids rsms/BladeState rsms/RotorHarmonics rsms/RotorState rsms/HealthStatus rsms/SessionConfiguration"
subscribe[run]=""
publish[replay]="rsms/*"
subscribe[replay]=""
for r in "${roles[@]}"; do partitions[$r]="*"; done
partitions[replay]="replay*"

quiet() {  # runs a command, prints its output only when it fails
  local out
  out=$("$@" 2>&1) || { echo "$0: failed: $*" >&2; echo "$out" >&2; exit 1; }
}

# A minimal `openssl ca` configuration: it is the only openssl command that sets arbitrary validity dates.
make_ca_config() {  # NAME
  local d="$ca/$1.db"
  mkdir -p "$d"
  : >"$d/index.txt"
  echo 1000 >"$d/serial"
  cat >"$ca/$1.cnf" <<CNF
[ ca ]
default_ca = this_ca
[ this_ca ]
dir = $d
database = $d/index.txt
serial = $d/serial
new_certs_dir = $d
certificate = $ca/$1.cert.pem
private_key = $ca/$1.key.pem
default_md = sha256
policy = any
unique_subject = no
preserve = yes
copy_extensions = none
x509_extensions = leaf
[ any ]
countryName = optional
organizationName = optional
commonName = supplied
[ leaf ]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
[ req ]
distinguished_name = dn
[ dn ]
CNF
}

new_key() { quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1"; chmod 600 "$1"; }

new_ca() {  # NAME "CN"  -> $ca/NAME.key.pem, $ca/NAME.cert.pem (self-signed, 10 years)
  new_key "$ca/$1.key.pem"
  quiet openssl req -new -x509 -sha256 -days 3650 -key "$ca/$1.key.pem" -out "$ca/$1.cert.pem" \
    -subj "/C=DE/O=RSMS test PKI/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
  make_ca_config "$1"
}

issue() {  # CA-NAME KEY CN OUT [STARTDATE ENDDATE]  -> a leaf certificate for CN=..., signed by CA-NAME
  local csr="$ca/$3.csr"
  quiet openssl req -new -sha256 -key "$2" -subj "/C=DE/O=RSMS test PKI/CN=$3" -out "$csr"
  local validity=(-days 3650)
  [[ $# -ge 6 ]] && validity=(-startdate "$5" -enddate "$6")
  quiet openssl ca -batch -notext -config "$ca/$1.cnf" -in "$csr" -out "$4" "${validity[@]}"
  rm -f "$csr"
}

sign() {  # CA-NAME IN.xml OUT.p7s  (S/MIME, text mode: what Fast DDS's PKCS7_verify expects)
  quiet openssl smime -sign -text -in "$2" -out "$3" -signer "$ca/$1.cert.pem" -inkey "$ca/$1.key.pem"
}

topics_xml() {  # "topic topic ..." PARTITION
  local t
  echo "          <topics>"
  for t in $1; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
  echo "          <partitions><partition>$2</partition></partitions>"
}

permissions_xml() {  # ROLE PUBLISH SUBSCRIBE PARTITION [NOT_BEFORE NOT_AFTER] -> stdout
  local now until
  now=${5:-$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')}
  until=${6:-$(date -u +%Y-%m-%dT%H:%M:%S -d '+10 years')}
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="rsms-$1">
      <subject_name>CN=rsms-$1,$org</subject_name>
      <validity><not_before>$now</not_before><not_after>$until</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
XML
  if [[ -n $2 ]]; then
    echo "        <publish>"
    topics_xml "$2" "$4"
    echo "        </publish>"
  fi
  if [[ -n $3 ]]; then
    echo "        <subscribe>"
    topics_xml "$3" "$4"
    echo "        </subscribe>"
  fi
  cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
}

new_ca identity_ca "RSMS test identity CA"
new_ca permissions_ca "RSMS test permissions CA"
cp "$ca/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
cp "$ca/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
cp "$here/governance.xml" "$dir/governance.xml"
if $payload_only; then  # the cheaper variant measured in docs/security.md: samples encrypted, RTPS headers not
  sed -i -e 's|<rtps_protection_kind>ENCRYPT<|<rtps_protection_kind>NONE<|' \
    -e 's|<metadata_protection_kind>ENCRYPT<|<metadata_protection_kind>NONE<|' "$dir/governance.xml"
fi
sign permissions_ca "$dir/governance.xml" "$dir/governance.p7s"

for r in "${roles[@]}"; do
  new_key "$dir/$r.key.pem"
  issue identity_ca "$dir/$r.key.pem" "rsms-$r" "$dir/$r.cert.pem"
  permissions_xml "$r" "${publish[$r]}" "${subscribe[$r]}" "${partitions[$r]}" >"$dir/$r.permissions.xml"
  sign permissions_ca "$dir/$r.permissions.xml" "$dir/$r.permissions.p7s"
done

if $fixtures; then
  f="$dir/fixtures"
  mkdir -p "$f"
  # The estimation identity's key with a certificate that expired in 2020.
  issue identity_ca "$dir/estimation.key.pem" "rsms-estimation" "$f/expired.cert.pem" 20200101000000Z 20200102000000Z
  # A CA nobody trusts: the estimation subject signed by it, and documents that let pai publish everything.
  new_ca rogue_ca "RSMS rogue CA"
  cp "$ca/rogue_ca.cert.pem" "$f/rogue_ca.cert.pem"
  issue rogue_ca "$dir/estimation.key.pem" "rsms-estimation" "$f/wrong_ca.cert.pem"
  permissions_xml pai "rsms/*" "rsms/*" "*" >"$f/forged_pai.permissions.xml"
  sign rogue_ca "$f/forged_pai.permissions.xml" "$f/forged_pai.permissions.p7s"
  sign rogue_ca "$dir/governance.xml" "$f/forged_governance.p7s"
  # Genuine estimation permissions whose grant ended in 2020.
  permissions_xml estimation "${publish[estimation]}" "${subscribe[estimation]}" "*" 2019-01-01T00:00:00 \
    2020-01-01T00:00:00 >"$f/expired_grant.permissions.xml"
  sign permissions_ca "$f/expired_grant.permissions.xml" "$f/expired_grant.permissions.p7s"
fi
echo "$0: test PKI in $dir (roles: ${roles[*]})"
