#!/bin/sh
# The library's ABI against the one recorded in abi/libc3d.abi (abidw's
# XML of the public types and functions).
#   tools/api/abi.sh check LIBRARY [SRCDIR]   abidiff: fails on any change
#   tools/api/abi.sh update LIBRARY [SRCDIR]  records LIBRARY's ABI (do this
#                                             on purpose, in its own commit,
#                                             with SOVERSION raised on a break)
# The library must be built with debug information (the default build type
# RelWithDebInfo has it).
set -u
mode=${1:-}; lib=${2:-}; src=${3:-$(dirname "$0")/../..}
[ -n "$mode" ] && [ -n "$lib" ] || { echo "usage: abi.sh check|update LIBRARY [SRCDIR]" >&2; exit 2; }
for c in abidw abidiff; do
  command -v $c >/dev/null 2>&1 || { echo "SKIP: $c not found (apt-get install abigail-tools)"; exit 77; }
done
ref=$src/abi/libc3d.abi
t=$(mktemp -d) || exit 1
trap 'rm -rf "$t"' EXIT
# only the types reachable from the public header count; no paths recorded
abidw --headers-dir "$src/include" --no-corpus-path --no-comp-dir-path --drop-private-types \
  "$lib" >"$t/now.abi" || { echo "FAIL: abidw could not read $lib"; exit 1; }
case $mode in
  update)
    mkdir -p "$src/abi" && cp "$t/now.abi" "$ref" && echo "recorded $ref"; exit 0 ;;
  check)
    [ -f "$ref" ] || { echo "FAIL: no recorded ABI $ref (tools/api/abi.sh update)"; exit 1; }
    if abidiff --suppressions "$src/abi/suppressions.txt" "$ref" "$t/now.abi" >"$t/diff"; then
      echo "ok: the ABI is the one recorded in abi/libc3d.abi"; exit 0
    fi
    cat "$t/diff"
    echo "FAIL: the ABI changed (intended? tools/api/abi.sh update, and SOVERSION on a break)"
    exit 1 ;;
  *) echo "usage: abi.sh check|update LIBRARY [SRCDIR]" >&2; exit 2 ;;
esac
