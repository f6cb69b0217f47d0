#!/usr/bin/env bash
# The main job end to end, as a newcomer without a display runs it: scripts/run
# on an empty store starts the server, extracts the sample document and says
# how to connect; a second run on the same store reuses the document; the
# server stops with the script; a server that was already running is used and
# left running.
#
#   tests/scripts/run_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
root=$1
build=$2
tmp=$(mktemp -d)
script_pid=""
server_pid=""
cleanup() {
  if [ -n "$script_pid" ]; then kill -TERM "$script_pid" 2>/dev/null || true; fi
  if [ -n "$server_pid" ]; then kill -TERM "$server_pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
export BUILD_DIR=$build SKELETONLAB_LISTEN=unix:$tmp/skl.sock SKELETONLAB_DATA_DIR=$tmp/data
unset DISPLAY
cli() { "$build/client/cli/skeletonlab" --server "$SKELETONLAB_LISTEN" "$@"; }

# Starts scripts/run in the background and waits until it serves.
start() {
  "$root/scripts/run" > "$1" 2>&1 &
  script_pid=$!
  for _ in $(seq 1 1200); do
    grep -q "Ctrl-C stops the server" "$1" && return 0
    kill -0 "$script_pid" 2>/dev/null || break
    sleep 0.1
  done
  echo "scripts/run did not come up; it printed:" >&2
  cat "$1" >&2
  exit 1
}
stop() {
  kill -TERM "$script_pid"
  wait "$script_pid" || true
  script_pid=""
  if cli health > /dev/null 2>&1; then
    echo "the server still answers after scripts/run ended" >&2
    exit 1
  fi
}

start "$tmp/first"
cat "$tmp/first"
grep -q "importing the sample" "$tmp/first"
doc=$(sed -n 's/^SkeletonLab is serving at .* Sample document: //p' "$tmp/first")
[ -n "$doc" ] || { echo "no sample document id printed" >&2; exit 1; }
info=$(cli --json info "$doc")
echo "$info" | grep -q '"name": "octopus"' || { echo "not the octopus: $info" >&2; exit 1; }
echo "$info" | grep -q '"mesh": "[0-9a-f]\{64\}"' || { echo "the sample has no mesh: $info" >&2; exit 1; }
grep -q "skeletonlab-desktop --server $SKELETONLAB_LISTEN --document $doc" "$tmp/first"
stop

start "$tmp/second"
if grep -q "importing the sample" "$tmp/second"; then
  echo "the second run imported the sample again" >&2
  exit 1
fi
grep -q "Sample document: $doc" "$tmp/second"
stop

# A server that was already running is used and left running, and said to be.
"$build/server/skeletonlab-server" --listen "$SKELETONLAB_LISTEN" --data-dir "$SKELETONLAB_DATA_DIR" \
  > "$tmp/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 300); do cli health > /dev/null 2>&1 && break; sleep 0.1; done
"$root/scripts/run" > "$tmp/third" 2>&1
cat "$tmp/third"
grep -q "a server already answers" "$tmp/third"
grep -q "was running before this script and stays up" "$tmp/third"
if grep -q "Ctrl-C stops the server" "$tmp/third"; then
  echo "scripts/run promised to stop a server it did not start" >&2
  exit 1
fi
cli health > /dev/null
kill -TERM "$server_pid"
wait "$server_pid" || true
server_pid=""
echo "scripts/run: sample $doc served, reused, the server stopped with the script, a running server left up"
