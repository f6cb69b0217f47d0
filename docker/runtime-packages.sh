#!/usr/bin/env bash
# Prints the Debian packages that hold the shared libraries the given binaries
# load, one a line: what the runtime image must install. Run where the
# binaries were built (the build stage of docker/Dockerfile).
#
#   docker/runtime-packages.sh build/server/skeletonlab-server build/client/cli/skeletonlab
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: $0 BINARY..." >&2; exit 2; }
libs=$(ldd "$@" | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' | sort -u)
for lib in $libs; do
  found=""
  # Merged /usr: the package database may know the file under either prefix.
  for path in "$lib" "$(readlink -f "$lib")" "/usr${lib#/usr}" "${lib#/usr}"; do
    if pkg=$(dpkg-query -S "$path" 2>/dev/null); then
      found=${pkg%%:*}
      break
    fi
  done
  if [ -z "$found" ]; then
    echo "runtime-packages: no package holds $lib" >&2
    exit 1
  fi
  echo "$found"
done | sort -u
