#!/usr/bin/env bash
# Installs what is missing, builds (Release), and runs the demo on the embedded
# default database:
#  1. `interpose demo`: local synthesis (reach poses, a slope-sweep walk);
#  2. the networked product as real processes on loopback: one interpose-server,
#     four headless interpose-client processes (reach-motion, walk, write and
#     mixed scenarios, each with a cold database cache; the mixed one records
#     the whole room to BVH under build/demo-recording/) and a few dozen bots
#     in one room for about fifteen seconds; then what each reported.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build/release --target interpose interpose-server interpose-client interpose-bots

bin=build/release
"$bin/common/cli/interpose" demo

seconds=${INTERPOSE_DEMO_SECONDS:-15}
bots=${INTERPOSE_DEMO_BOTS:-30}
work=$(mktemp -d)
server_pid=""
cleanup() {
  [[ -n "$server_pid" ]] && kill "$server_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

echo
echo "== network demo: server + 4 clients + $bots bots on loopback for ${seconds}s =="
"$bin/server/interpose-server" --address 127.0.0.1 --port 0 --stats-ms 5000 >"$work/server.log" 2>&1 &
server_pid=$!
port=""
for _ in $(seq 1 200); do  # the server builds the database, then listens: up to 20 s
  port=$(sed -n 's/.*event=listening .*port=\([0-9]*\).*/\1/p' "$work/server.log" | head -n 1)
  [[ -n "$port" ]] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$work/server.log"; echo "demo: server exited"; exit 1; }
  sleep 0.1
done
[[ -n "$port" ]] || { cat "$work/server.log"; echo "demo: server did not start listening"; exit 1; }
grep -m1 "event=listening" "$work/server.log"

scenarios=(reach-motion walk write mixed)
recording=build/demo-recording
rm -rf "$recording"
client_pids=()
for scenario in "${scenarios[@]}"; do
  record=()
  [[ $scenario == mixed ]] && record=(--record "$recording")
  "$bin/client/interpose-client" --port "$port" --room demo --name "client-$scenario" --scenario "$scenario" \
    --duration-s "$seconds" --checksum-s 1 --cache-dir "$work/cache-$scenario" "${record[@]}" \
    >"$work/client-$scenario.txt" 2>&1 &
  client_pids+=($!)
done
bots_ok=0
"$bin/client/interpose-bots" --port "$port" --room demo --bots "$bots" --rate 1 --warmup-ms 1000 \
  --duration-ms $(( (seconds - 3) * 1000 )) --drain-ms 1000 --cache-dir "$work/cache-bots" >"$work/bots.txt" 2>&1 || bots_ok=$?
clients_ok=0
for pid in "${client_pids[@]}"; do wait "$pid" || clients_ok=1; done
kill -INT "$server_pid" && wait "$server_pid" || true
server_pid=""

for scenario in "${scenarios[@]}"; do
  echo; echo "-- interpose-client ($scenario scenario)"; cat "$work/client-$scenario.txt"
done
echo; echo "-- interpose-bots"; cat "$work/bots.txt"
echo; echo "-- interpose-server (last stats)"; grep "event=stats" "$work/server.log" | tail -n 1 || true
echo
if [[ $clients_ok -eq 0 && $bots_ok -eq 0 ]]; then
  echo "demo: every client synthesized every avatar and their pose checksums agreed; no errors"
  echo "demo: the room, as the mixed client saw it, is in $recording/ (one BVH per avatar, for Blender or any BVH viewer)"
else
  echo "demo: a client or the bots reported a problem (see above)"; exit 1
fi
