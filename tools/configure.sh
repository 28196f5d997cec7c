#!/bin/sh
# Configures BUILD_DIR with CMake when it needs it: no cache yet, flags
# given, or an optional part (libmatio, numpy, ...) appeared or went away
# since the last configure (tools/deps.sh fingerprint, kept in
# BUILD_DIR/.c3d-deps).  Run by the Makefile before every build.
#
#   tools/configure.sh BUILD_DIR BUILD_TYPE [CMAKE_FLAGS...]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=$1 type=$2
shift 2

fingerprint=$(sh "$here/deps.sh" fingerprint)
stamp=$build/.c3d-deps
why=
if [ ! -f "$build/CMakeCache.txt" ]; then
  why=new
elif [ $# -gt 0 ]; then
  why=flags
elif [ "$(cat "$stamp" 2>/dev/null)" != "$fingerprint" ]; then
  why=deps
fi
[ -n "$why" ] || exit 0

set -- -DCMAKE_BUILD_TYPE="$type" "$@"
[ -n "${C3D_PYTHON:-}" ] && set -- -DPython3_EXECUTABLE="$C3D_PYTHON" "$@"
if [ "$why" = deps ]; then
  echo "configure: optional parts changed since the last configure; looking again"
  # pkg-config and FindPython keep what they found in the cache: forget it
  # so that a part that went away is not used (one that appeared is found
  # anyway)
  set -- -U '__pkg_config_checked_*' -U '_Python3_*' "$@"
fi
cmake -S "$here/.." -B "$build" "$@"
printf '%s\n' "$fingerprint" >"$stamp"
