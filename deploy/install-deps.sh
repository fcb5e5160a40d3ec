#!/usr/bin/env bash
# Installs every Debian package KVP needs to build, test and run the demo.
# Idempotent: when everything is present it prints nothing and exits 0.
# Usage: deploy/install-deps.sh        (as root, or with sudo available)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang-format
  # testing and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # DDS (C API, idlc, ddsperf)
  cyclonedds-dev cyclonedds-tools
  # DDS Security: the OMG plugins (libdds_security_{auth,ac,crypto}) and openssl, used by
  # deploy/security/make-deployment.sh
  libddsc0debian openssl
  # geometry and motion
  libeigen3-dev libfcl-dev libccd-dev libompl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libassimp-dev libceres-dev libqhull-dev libmeshoptimizer-dev libbullet-extras-dev
  liburdfdom-dev
  # configuration, logging, command lines
  libyaml-cpp-dev libfmt-dev libspdlog-dev libcli11-dev nlohmann-json3-dev
  # plan pictures in-process through Graphviz's library (libgvc, its layout and render
  # plugins), the dot program for by-hand use, and process tools used by the tests
  libgraphviz-dev graphviz procps iproute2
  # the tests and the demo check every plan JSON against idl/schema/kvp-plan-1.schema.json
  python3-jsonschema
  # kvp-web (client/web/): its HTTP server is Debian's cpp-httplib (a small library with
  # pkg-config; nothing vendored); its browser test drives Debian's headless Chromium with
  # python3-selenium
  libcpp-httplib-dev chromium chromium-driver python3-selenium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
