#!/usr/bin/env bash
# Start or stop the services the tests use besides the LLM server: the bimnav plan service and
# a Dask cluster (one scheduler, two worker processes), all on loopback.
#
#   .ci/services.sh start   # prints KEY=VALUE lines to export:
#                           #   BIMNAV_SERVICE_URL, BIMNAV_SERVICE_TOKEN, BIMNAV_DASK_SCHEDULER
#   .ci/services.sh stop    # stops them by their PIDs
#
# PIDs, logs and the token file go to .ci/services.* (gitignored). Waits at most
# $BIMNAV_SERVICE_WAIT_S (default 120) seconds for each to answer.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
PYTHON="${PYTHON:-python}"
WAIT_S="${BIMNAV_SERVICE_WAIT_S:-120}"
PIDS="$HERE/services.pids"
TOKENS="$HERE/services.tokens"

free_port() { "$PYTHON" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

wait_for() {  # wait_for NAME PYTHON-CHECK
  local deadline=$((SECONDS + WAIT_S))
  until "$PYTHON" -c "$2" >/dev/null 2>&1; do
    if (( SECONDS >= deadline )); then echo "$1 not ready after ${WAIT_S}s; see $HERE/services.*.log" >&2; stop; exit 1; fi
    sleep 1
  done
}

start() {
  : >"$PIDS"
  local token sport dport
  token="$("$PYTHON" -c 'import secrets; print(secrets.token_hex(24))')"
  umask 077
  echo "$token write" >"$TOKENS"
  sport="$(free_port)"
  nohup "$PYTHON" -m bimnav.cli serve --host 127.0.0.1 --port "$sport" --models-dir "$ROOT/src/bimnav/examples" \
    --tokens "$TOKENS" >"$HERE/services.serve.log" 2>&1 &
  echo $! >>"$PIDS"
  dport="$(free_port)"
  nohup "$PYTHON" -m distributed.cli.dask_scheduler --host 127.0.0.1 --port "$dport" --dashboard-address :0 \
    >"$HERE/services.scheduler.log" 2>&1 &
  echo $! >>"$PIDS"
  wait_for "the Dask scheduler" "import socket; socket.create_connection(('127.0.0.1', $dport), 2)"
  for n in 1 2; do
    nohup "$PYTHON" -m distributed.cli.dask_worker "tcp://127.0.0.1:$dport" --nworkers 1 --nthreads 1 \
      --host 127.0.0.1 --dashboard-address :0 --name "ci-worker-$n" >"$HERE/services.worker$n.log" 2>&1 &
    echo $! >>"$PIDS"
  done
  wait_for "the plan service" "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$sport/v1/health', timeout=5)"
  wait_for "two Dask workers" "
from distributed import Client
with Client('tcp://127.0.0.1:$dport', timeout=5) as c:
    assert len(c.scheduler_info()['workers']) >= 2"
  echo "BIMNAV_SERVICE_URL=http://127.0.0.1:$sport"
  echo "BIMNAV_SERVICE_TOKEN=$token"
  echo "BIMNAV_DASK_SCHEDULER=tcp://127.0.0.1:$dport"
}

stop() {
  [[ -f "$PIDS" ]] || return 0
  local pid
  while read -r pid; do
    [[ -n "$pid" ]] && kill "$pid" 2>/dev/null || true
  done <"$PIDS"
  sleep 1
  while read -r pid; do
    [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
  done <"$PIDS"
  rm -f "$PIDS" "$TOKENS"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
