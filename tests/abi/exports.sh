#!/bin/sh
# The shared library exports exactly the functions include/c3d.h declares
# (C3D_API): no internal c3d__ function, no test hook, none missing.
#   exports.sh LIBRARY HEADER
set -u
lib=$1 header=$2
command -v nm >/dev/null 2>&1 || { echo "SKIP: nm not found (binutils)"; exit 77; }
t=$(mktemp -d) || exit 1
trap 'rm -rf "$t"' EXIT
nm -D --defined-only "$lib" | awk '$2 ~ /^[TWDBRV]$/ { print $3 }' | sed 's/@.*//' | sort -u >"$t/exported"
grep -E '^C3D_API ' "$header" | grep -oE '\bc3d_[a-z0-9_]+\(' | tr -d '(' | sort -u >"$t/declared"
n=$(wc -l <"$t/declared")
[ "$n" -gt 100 ] || { echo "FAIL: only $n C3D_API functions found in $header"; exit 1; }
if ! cmp -s "$t/exported" "$t/declared"; then
  echo "FAIL: exported symbols differ from the header's C3D_API functions"
  echo "  exported, not declared:"; comm -23 "$t/exported" "$t/declared" | sed 's/^/    /'
  echo "  declared, not exported:"; comm -13 "$t/exported" "$t/declared" | sed 's/^/    /'
  exit 1
fi
echo "ok: $n functions exported, each declared in c3d.h"
