#!/usr/bin/env bash
# Renders a .gltf/.glb to a PNG for looking at it (by hand; not part of any test or CI run):
# headless chromium with three.js from Debian's libjs-three (chromium and libjs-three must be
# installed; nothing is fetched). z up, as the project's frames.
#   tests/support/render/render_gltf.sh scene.gltf out.png [EYE_X,Y,Z] [AT_X,Y,Z]
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 FILE.gltf|.glb OUT.png [eye x,y,z] [look-at x,y,z]" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/gltf_view.html" "$work/view.html"
ln -s /usr/share/javascript/three "$work/three"
src=$(realpath "$1")
cp "$src" "$work/"
bin="${src%.*}.bin"
[ -f "$bin" ] && cp "$bin" "$work/"
chromium --headless=new --no-sandbox --disable-gpu --use-gl=swiftshader --enable-unsafe-swiftshader \
  --allow-file-access-from-files --window-size=1200,900 --virtual-time-budget=10000 \
  --screenshot="$(realpath -m "$2")" \
  "file://$work/view.html?f=$(basename "$src")&eye=${3:--1.5,-3,2.5}&at=${4:-0.5,-0.5,0.3}" \
  >/dev/null 2>&1
echo "rendered $2"
