#!/usr/bin/env bash
# Revokes one identity of a deployment made by make-deployment.sh (a lost or compromised robot,
# a client that leaves):
#   revoke.sh OUTDIR IDENTITY
# adds its certificate to the CA's revocation list OUTDIR/ca/crl.pem, which every identity's
# configuration names (<CRL>), and drops it from identities.txt. Then copy ca/crl.pem to every
# host and restart the processes: Cyclone reads the list when a participant is created, and
# from then on refuses the handshake of the revoked certificate ("certificate revoked"). The
# other identities keep working; no new keys are needed.
set -euo pipefail
[ $# -eq 2 ] || { sed -n '2,10p' "$0" >&2; exit 2; }
out=$1
id=$2
[ -f "$out/$id/cert.pem" ] || { echo "no identity $id in $out" >&2; exit 1; }
openssl ca -config "$out/ca/openssl.cnf" -keyfile "$out/ca/ca.key" -cert "$out/ca/ca.pem" \
  -revoke "$out/$id/cert.pem" 2>/dev/null
openssl ca -config "$out/ca/openssl.cnf" -keyfile "$out/ca/ca.key" -cert "$out/ca/ca.pem" \
  -gencrl -out "$out/ca/crl.pem" 2>/dev/null
grep -v " $id " "$out/identities.txt" >"$out/identities.txt.new" || true
mv "$out/identities.txt.new" "$out/identities.txt"
echo "revoked $id: $(openssl crl -in "$out/ca/crl.pem" -noout -text | grep -c 'Serial Number') certificate(s) in $out/ca/crl.pem; restart the processes"
