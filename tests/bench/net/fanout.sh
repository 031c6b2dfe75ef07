#!/usr/bin/env bash
# Fan-out benchmark on loopback: starts interpose-server on a free port, runs
# interpose-bots against it with the given arguments, prints the bots' report
# and the CPU seconds the server used during the run. Bounded by `timeout`.
#   [SERVER_ARGS="interpose-server args"] tests/bench/net/fanout.sh <build-dir> [interpose-bots args...]
# e.g. tests/bench/net/fanout.sh build/release --bots 1000 --rate 1 --duration-ms 10000
#      SERVER_ARGS="--write-coalesce-us 0" tests/bench/net/fanout.sh build/release --bots 100 --rate 20
# SERVER_PREFIX / BOTS_PREFIX run before each executable, e.g. "taskset -c 0"
# and "taskset -c 1" to give each process its own core.
set -euo pipefail
build="${1:?build dir}"
shift
port=$(( 20000 + RANDOM % 20000 ))
${SERVER_PREFIX:-} "$build/server/interpose-server" --port "$port" --log-level warn --stats-ms 0 --max-clients 5000 ${SERVER_ARGS:-} &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
sleep 0.5
ticks() { awk '{print $14 + $15}' "/proc/$server/stat"; }
before=$(ticks)
start=$(date +%s.%N)
status=0
${BOTS_PREFIX:-} timeout 300 "$build/client/interpose-bots" --port "$port" "$@" || status=$?
end=$(date +%s.%N)
after=$(ticks)
hz=$(getconf CLK_TCK)
echo "server cpu: $(echo "($after - $before) / $hz" | bc -l | cut -c1-6) s over $(echo "$end - $start" | bc -l | cut -c1-6) s wall; load average: $(cut -d' ' -f1-3 /proc/loadavg)"
exit $status
