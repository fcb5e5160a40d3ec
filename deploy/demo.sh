#!/usr/bin/env bash
# The KVP demo: installs what it needs, builds, then runs both scenarios of the founding paper
# end to end over DDS on the embedded loopback configuration:
#   MOBILE MANIPULATION: a Robotino + Katana inserts block b1 under a stack of 3, keeping order;
#   FORCE SENSING: an arm lifts 3 containers, senses which are spillable, carries those upright.
# One kvp-server plans and executes; kvp-sim holds the ground truth; one kvp-agent process per
# robot role executes steps; `kvp monitor` shows each plan live. Each plan is written as JSON,
# DOT, SVG and PNG (the executed path marked) and each scene as glTF into the output folder.
# kvp-web serves the live view to a
# browser beside the run (its URL is printed; KVP_WEB_PORT, default 0: any free port), and a
# headless Chromium leaves a screenshot of it during FORCE SENSING's execution in
# $KVP_DEMO_OUT/force_sensing-web.png.
# Environment: KVP_BUILD_DIR (build/), KVP_DEMO_OUT (build/demo), KVP_DEMO_DOMAIN (DDS domain
# id, 0), KVP_DEMO_SPEED (simulated seconds per second, 10).
# --secure: the same with DDS Security (deploy/security/README.md): a fresh deployment made by
# deploy/security/make-deployment.sh into $KVP_DEMO_OUT/security, one identity per process.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
secure=0
case ${1:-} in
  --secure) secure=1 ;;
  "") ;;
  *) echo "usage: $0 [--secure]" >&2; exit 2 ;;
esac
build=${KVP_BUILD_DIR:-$root/build}
out=${KVP_DEMO_OUT:-$build/demo}
domain=${KVP_DEMO_DOMAIN:-0}
speed=${KVP_DEMO_SPEED:-10}

"$root/deploy/install-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)" --target kvp-server kvp-agent kvp-sim kvp kvp-scene kvp-plan kvp-web
mkdir -p "$out"
bin_server=$build/server/kvp-server
bin_scene=$build/server/kvp-scene
bin_agent=$build/drivers/kvp-agent
bin_sim=$build/drivers/kvp-sim
bin_web=$build/client/web/kvp-web
kvp=("$build/client/kvp" --domain-id "$domain" --timeout 60)

# dds IDENTITY: the options that put a process under IDENTITY (nothing when not --secure).
dds() { [ "$secure" -eq 0 ] || printf '%s\n' --dds-config "$out/security/$1.xml"; }
if [ "$secure" -eq 1 ]; then
  rm -rf "$out/security"
  "$root/deploy/security/make-deployment.sh" "$out/security" --client demo \
    --agent robotino1:base --agent robotino1:arm --agent lwr1:arm --agent lwr1:force
  kvp+=(--dds-config "$out/security/client-demo.xml")
  export KVP_SECURITY_IDENTITIES=$out/security/identities.txt  # read by kvp-server only
fi

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

echo "== kvp-server on DDS domain $domain (loopback$([ "$secure" -eq 0 ] || echo ", DDS Security")), logs in $out/"
"$bin_server" --config "$root/deploy/server.yaml" --domain-id "$domain" $(dds server) \
  --journal "$out/server-journal.jsonl" >"$out/server.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "up" "$out/server.log" 2>/dev/null && break; sleep 0.1; done
grep -q "up" "$out/server.log" || { cat "$out/server.log"; echo "kvp-server did not start"; exit 1; }
echo "   kvp-server is up"

# kvp-web: monitor rights only (it writes nothing on DDS), on 127.0.0.1.
"$bin_web" --domain-id "$domain" $([ "$secure" -eq 0 ] || echo --dds-config "$out/security/client-demo.xml") \
  --port "${KVP_WEB_PORT:-0}" --scene "$out/force_sensing-scene.glb" >"$out/web.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "^kvp-web: http" "$out/web.log" 2>/dev/null && break; sleep 0.1; done
web_url=$(sed -n 's/^kvp-web: \(http[^ ]*\).*/\1/p' "$out/web.log")
[ -n "$web_url" ] || { cat "$out/web.log"; echo "kvp-web did not start"; exit 1; }
echo "== kvp-web: open $web_url in a browser on this machine (fleet, requests, live plans)"

# web_screenshot ID PNG: once request ID executes a step, a headless Chromium screenshot of
# kvp-web's page on it (?snapshot: the state at load, so the virtual time budget ends).
web_screenshot() {
  local id=$1 png=$2
  for _ in $(seq 600); do
    /usr/bin/python3 - "$web_url" "$id" <<'PY' && break
import json, sys, urllib.parse, urllib.request
url, rid = sys.argv[1], sys.argv[2]
try:
    with urllib.request.urlopen(url + "api/request?id=" + urllib.parse.quote(rid, safe=""), timeout=5) as r:
        d = json.load(r)
except Exception:
    sys.exit(1)
sys.exit(0 if any(e["state"] == "active" for e in d["executed"]) else 1)
PY
    sleep 0.05
  done
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1400,1000 \
    --virtual-time-budget=5000 --screenshot="$png" "${web_url}?snapshot#$id" >/dev/null 2>&1 ||
    echo "   (no screenshot: chromium failed)"
}

# run_scenario NAME SCENARIO ROBOT PROBLEM ROLE...
run_scenario() {
  local name=$1 scenario=$2 robot=$3 problem=$4
  shift 4
  local started=("${pids[@]}")
  echo
  echo "== $name: simulator and agents for $robot (${*})"
  "$bin_sim" --domain-id "$domain" $(dds simulator) --scenario "$scenario" --speed "$speed" >"$out/$name-sim.log" 2>&1 &
  pids+=($!)
  local scenario_pids=($!)
  for role in "$@"; do
    "$bin_agent" --domain-id "$domain" $(dds "agent-$robot-$role") --scenario "$scenario" \
      --robot "$robot" --role "$role" \
      --speed "$speed" >"$out/$name-agent-$role.log" 2>&1 &
    pids+=($!)
    scenario_pids+=($!)
  done
  "$bin_scene" --domain-id "$domain" $(dds scene) --output "$out/$name-scene.glb"
  local id="demo-$name-$$"
  "${kvp[@]}" execute -d "$name" -p "$problem" -r "$robot" --request-id "$id" \
    >"$out/$name-execute.log" 2>&1 &
  local exec_pid=$!
  # `kvp monitor ID` says at once when the server knows no such request: start it once the
  # request is sent.
  for _ in $(seq 300); do grep -q "sent to domain" "$out/$name-execute.log" 2>/dev/null && break; sleep 0.1; done
  local shot_pid=
  if [ "$name" = force_sensing ]; then
    web_screenshot "$id" "$out/$name-web.png" &
    shot_pid=$!
  fi
  # The live view: refreshed as status arrives, until the request ends.
  "${kvp[@]}" monitor "$id" --color never || true
  local rc=0
  wait "$exec_pid" || rc=$?
  tail -n 3 "$out/$name-execute.log"
  if [ -n "$shot_pid" ]; then
    wait "$shot_pid" || true
    [ -f "$out/$name-web.png" ] && echo "   kvp-web's page during the execution: $out/$name-web.png"
  fi
  # The pictures mark the executed path (green), the branches taken and any failed step.
  for fmt in json dot svg png; do
    "${kvp[@]}" export "$id" --format "$fmt" --executed --output "$out/$name-plan.$fmt" ||
      echo "   (no $fmt export: see above)"
  done
  # Where the execution ended: every step with its revision, robot, role, times and outcome.
  "${kvp[@]}" status "$id" --format json >"$out/$name-status.json" ||
    echo "   (no status: see above)"
  for p in "${scenario_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${scenario_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=("${started[@]}")
  [ "$rc" -eq 0 ] || { echo "$name: the request did not succeed (exit $rc)"; return 1; }
  echo "   $name: succeeded; plan and scene in $out/$name-{plan.json,plan.dot,plan.svg,plan.png,scene.glb}"
}

run_scenario mobile_manipulation "$root/deploy/scenarios/mobile_manipulation.yaml" robotino1 \
  "$root/deploy/domains/problems/stacking-03.kvp" base arm
run_scenario force_sensing "$root/deploy/scenarios/force_sensing.yaml" lwr1 \
  "$root/deploy/domains/problems/force-03.kvp" arm force

echo
echo "== the MOBILE MANIPULATION plan's swept volumes (kvp-plan with geometry, no DDS)"
"$build/server/kvp-plan" "$root/deploy/domains/mobile_manipulation.kvp" \
  "$root/deploy/domains/problems/stacking-03.kvp" --world "$root/deploy/scenarios/mobile_manipulation.yaml" \
  --validate --gltf "$out/mobile_manipulation-swept.glb" | sed -n '/^motions/,$p'
echo "   swept volumes of every arm motion in $out/mobile_manipulation-swept.glb"

echo
echo "== every plan JSON of the demo against the plan schema (idl/schema/kvp-plan-1.schema.json)"
"$build/server/kvp-plan" "$root/deploy/domains/force_sensing.kvp" \
  "$root/deploy/domains/problems/force-03.kvp" --format json >"$out/force_sensing-kvp-plan.json"
python3 "$root/tests/schema/validate_plan.py" "$root/idl/schema/kvp-plan-1.schema.json" \
  "$out"/*-plan.json "$out"/*-status.json

echo
echo "== demo done: outputs in $out"
ls -1 "$out"
