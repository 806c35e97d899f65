#!/usr/bin/env bash
# Makes the DDS Security files a lab starts from, with openssl only (no network):
#   - a lab CA (ECDSA P-256, self-signed): ca_cert.pem, ca_key.pem. It is both the
#     identity CA and the permissions CA of the builtin plugins;
#   - an identity per participant, signed by the CA: host_cert.pem/host_key.pem and
#     cockpit_cert.pem/cockpit_key.pem;
#   - the governance document (config/dds-security/governance.xml) and one permissions
#     document per identity (config/dds-security/permissions_<name>.xml.in, filled in with
#     the identity's subject and validity), each signed by the CA as S/MIME:
#     governance.p7s, permissions_host.p7s, permissions_cockpit.p7s.
# With --test-peers it also makes two attackers for tests/transport/dds_security_test.cpp:
#   - rogue:  identity signed by the lab CA, permissions signed by the lab CA that grant
#             no write on any topic;
#   - forger: identity signed by the lab CA, permissions that grant the stick but are
#             signed by a CA of its own (forger_ca_cert.pem), i.e. forged (with the
#             governance signed by that CA too: governance_forger.p7s).
#
# With --identity NAME (repeatable) it also makes identity NAME, from the template
# config/dds-security/permissions_NAME.xml.in that the lab writes (e.g. a monitor that
# may only read: start from permissions_rogue.xml.in).
#
#   scripts/make-dds-security.sh OUT_DIR [--test-peers] [--identity NAME]... [--days N]
#
# Idempotent: an existing CA, key or certificate in OUT_DIR is kept (and checked against
# the CA); the documents are rendered and signed again on every run. Which files a
# machine needs (and which must stay on the admin's machine) is in docs/dds-security.md.
set -euo pipefail

usage() { echo "usage: $0 OUT_DIR [--test-peers] [--identity NAME]... [--days N]" >&2; exit 2; }
[ $# -ge 1 ] || usage
OUT=$1; shift
TEST_PEERS=0
EXTRA=()
DAYS=3650
while [ $# -gt 0 ]; do
  case $1 in
    --test-peers) TEST_PEERS=1 ;;
    --days) [ $# -ge 2 ] || usage; DAYS=$2; shift ;;
    --identity) [ $# -ge 2 ] || usage; EXTRA+=("$2"); shift ;;
    *) usage ;;
  esac
  shift
done
case $DAYS in ''|*[!0-9]*) echo "$0: --days $DAYS: must be a positive integer" >&2; exit 2 ;; esac
[ "$DAYS" -ge 1 ] || { echo "$0: --days $DAYS: must be >= 1" >&2; exit 2; }
for n in "${EXTRA[@]}"; do
  case $n in ''|*[!a-z0-9_]*) echo "$0: --identity $n: use lower-case letters, digits and _" >&2; exit 2 ;; esac
done
command -v openssl >/dev/null || { echo "$0: openssl not found (apt-get install openssl)" >&2; exit 1; }

REPO=$(cd "$(dirname "$0")/.." && pwd)
TEMPLATES=$REPO/config/dds-security
NAMES=(host cockpit)
[ "$TEST_PEERS" -eq 1 ] && NAMES+=(rogue)
NAMES+=("${EXTRA[@]}")
for n in "${NAMES[@]}"; do
  [ -f "$TEMPLATES/permissions_$n.xml.in" ] ||
    { echo "$0: --identity $n: $TEMPLATES/permissions_$n.xml.in: no such template" >&2; exit 2; }
done
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
umask 077  # private keys readable by their owner only
WROTE=()

# Subjects. Fast DDS matches a permissions document's <subject_name> against the
# identity certificate's subject, so both come from here.
SUBJ_BASE="/C=NL/O=cybercue lab"
subject_of() { echo "$SUBJ_BASE/CN=cybercue $1"; }

# ECDSA P-256 keys and ecdsa-with-SHA256 signatures: what the builtin PKI-DH plugin and
# the Access-Permissions plugin accept.
make_key() {  # path
  [ -s "$1" ] && return 0
  openssl ecparam -name prime256v1 -genkey -noout -out "$1.tmp"
  openssl pkcs8 -topk8 -nocrypt -in "$1.tmp" -out "$1"
  rm -f "$1.tmp"
  WROTE+=("$1")
}

make_ca() {  # prefix subject
  local key=$OUT/$1_key.pem cert=$OUT/$1_cert.pem
  make_key "$key"
  if [ ! -s "$cert" ]; then
    openssl req -new -x509 -sha256 -days "$DAYS" -key "$key" -subj "$2" -out "$cert" \
      -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign"
    WROTE+=("$cert")
  fi
}

make_identity() {  # name ca_prefix
  local key=$OUT/$1_key.pem cert=$OUT/$1_cert.pem
  local cakey=$OUT/$2_key.pem cacert=$OUT/$2_cert.pem
  make_key "$key"
  if [ -s "$cert" ] && ! openssl verify -CAfile "$cacert" "$cert" >/dev/null 2>&1; then
    echo "$0: $cert is not signed by $cacert: remove it (or the CA) and run again" >&2
    exit 1
  fi
  if [ ! -s "$cert" ]; then
    local ext=$OUT/.$1.ext csr=$OUT/.$1.csr
    printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$ext"
    openssl req -new -sha256 -key "$key" -subj "$(subject_of "$1")" -out "$csr"
    openssl x509 -req -sha256 -days "$DAYS" -in "$csr" -CA "$cacert" -CAkey "$cakey" \
      -set_serial "0x$(openssl rand -hex 16)" -extfile "$ext" -out "$cert" 2>/dev/null
    rm -f "$ext" "$csr"
    WROTE+=("$cert")
  fi
}

# The validity of a permissions grant is that of its identity certificate.
iso_date() {  # "notBefore=Jan  1 00:00:00 2026 GMT" -> 2026-01-01T00:00:00
  date -u -d "${1#*=}" +%Y-%m-%dT%H:%M:%S
}

# Renders permissions_<name>.xml from its template and signs it into
# permissions_<name>.p7s with the CA <ca_prefix>.
sign_permissions() {  # name ca_prefix
  local cert=$OUT/$1_cert.pem xml=$OUT/permissions_$1.xml
  local subject nb na
  # RFC 2253-like, in certificate order: what Fast DDS compares against.
  subject=$(openssl x509 -noout -subject -nameopt RFC2253 -in "$cert" | sed 's/^subject=//')
  nb=$(iso_date "$(openssl x509 -noout -startdate -in "$cert")")
  na=$(iso_date "$(openssl x509 -noout -enddate -in "$cert")")
  sed -e "s|@SUBJECT@|$subject|" -e "s|@NOT_BEFORE@|$nb|" -e "s|@NOT_AFTER@|$na|" \
    "$TEMPLATES/permissions_$1.xml.in" >"$xml.tmp"
  mv "$xml.tmp" "$xml"
  chmod 644 "$xml"
  sign_doc "$xml" "$OUT/permissions_$1.p7s" "$2"
  WROTE+=("$xml")
}

sign_doc() {  # in.xml out.p7s ca_prefix
  openssl smime -sign -text -in "$1" -out "$2.tmp" \
    -signer "$OUT/$3_cert.pem" -inkey "$OUT/$3_key.pem"
  mv "$2.tmp" "$2"
  chmod 644 "$2"
  WROTE+=("$2")
}

make_ca ca "$SUBJ_BASE/CN=cybercue lab CA"
chmod 644 "$OUT/ca_cert.pem"
cp "$TEMPLATES/governance.xml" "$OUT/governance.xml"
chmod 644 "$OUT/governance.xml"
sign_doc "$OUT/governance.xml" "$OUT/governance.p7s" ca

for n in "${NAMES[@]}"; do
  make_identity "$n" ca
  chmod 644 "$OUT/${n}_cert.pem"
  sign_permissions "$n" ca
done
if [ "$TEST_PEERS" -eq 1 ]; then
  make_ca forger_ca "/C=XX/O=not the lab/CN=forger CA"
  make_identity forger ca           # a genuine identity of the lab CA ...
  chmod 644 "$OUT/forger_cert.pem"
  sign_permissions forger forger_ca # ... with permissions the lab CA never signed
  # Its Fast DDS checks the governance against the same (forger's) CA.
  sign_doc "$OUT/governance.xml" "$OUT/governance_forger.p7s" forger_ca
fi

# Every signed document must verify against the CA that the participants trust.
for n in governance "${NAMES[@]/#/permissions_}"; do
  openssl smime -verify -text -in "$OUT/$n.p7s" -CAfile "$OUT/ca_cert.pem" -out /dev/null 2>/dev/null ||
    { echo "$0: $OUT/$n.p7s does not verify against $OUT/ca_cert.pem" >&2; exit 1; }
done

echo "make-dds-security: in $OUT"
for f in "${WROTE[@]}"; do echo "  wrote ${f#"$OUT"/}"; done
echo "  kept the rest; ca_key.pem signs documents: keep it off the lab machines"
