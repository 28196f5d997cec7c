#!/bin/sh
# Issue #16, versus ezc3d: in one run, `c3dtool bench` (decode_ms) and
# ezc3d's read of the same file (bench/vs_ezc3d.cpp, ezc3d_read_ms), their
# ratio `speedup`, and a check that both read the same values.  A
# benchmark, not a test: not in ctest or CI.  ezc3d is not part of the
# project; build it yourself and give its install prefix.
#
#   sh bench/vs_ezc3d.sh BUILD EZC3D_PREFIX [FILE]
#   (make vs-ezc3d EZC3D_PREFIX=... [FILE=...])
#
# BUILD holds c3dtool and bench/vs_ezc3d_sum (make all).  EZC3D_PREFIX is
# where ezc3d was installed (include/ezc3d/ezc3d_all.h, lib/libezc3d.*) or
# its build directory, then with EZC3D_INCLUDE=its source's include folder.  Without FILE a 224 MB float file is made
# (200 points x 50 000 frames, 32 channels x 10 samples) and deleted after.
# Environment: EZC3D_RUNS (3) ezc3d reads, REPEAT (5) c3dtool bench runs,
# CXX (c++), EZC3D_COMMIT (printed as given, to record what was built).
# Exit 2: ezc3d or our build absent; 1: a read failed or the values differ.
set -eu
[ $# -ge 2 ] || { echo "usage: sh bench/vs_ezc3d.sh BUILD EZC3D_PREFIX [FILE]" >&2; exit 2; }
build=$1 prefix=$2 file=${3:-}
runs=${EZC3D_RUNS:-3}
repeat=${REPEAT:-5}
cxx=${CXX:-c++}
here=$(cd "$(dirname "$0")" && pwd)
tool=$build/c3dtool
sum=$build/bench/vs_ezc3d_sum

for p in "$tool" "$sum"; do
  [ -x "$p" ] || { echo "vs_ezc3d: $p not built (make all BUILD=$build)" >&2; exit 2; }
done

# ezc3d's headers and library: an install prefix or a build directory.
inc=${EZC3D_INCLUDE:-$prefix/include}
[ -f "$inc/ezc3d/ezc3d_all.h" ] || {
  echo "vs_ezc3d: ezc3d absent: no $inc/ezc3d/ezc3d_all.h (give its install prefix)" >&2
  exit 2
}
lib=
for d in "$prefix/lib" "$prefix/lib64" "$prefix"; do
  if [ -f "$d/libezc3d.so" ] || [ -f "$d/libezc3d.a" ]; then lib=$d; break; fi
done
[ -n "$lib" ] || { echo "vs_ezc3d: ezc3d absent: no libezc3d under $prefix" >&2; exit 2; }
# a build directory keeps the generated ezc3dConfig.h in its own include/
extra=
[ "$inc" != "$prefix/include" ] && [ -d "$prefix/include" ] && extra="-I$prefix/include"

mkdir -p "$build/bench"
bin=$build/bench/vs_ezc3d
# shellcheck disable=SC2086
"$cxx" -std=c++11 -O2 -DNDEBUG -Wall -Wextra -Wpedantic -I"$inc" $extra "$here/vs_ezc3d.cpp" \
  -o "$bin" -L"$lib" -lezc3d -Wl,-rpath,"$lib"

made=
if [ -z "$file" ]; then
  mkdir -p "$build/bench-work"
  file=$build/bench-work/vs-ezc3d.c3d
  made=$file
  trap 'rm -f "$made"' EXIT INT TERM
  "$tool" synth "$file" --points 200 --frames 50000 --analog 32 --samples 10
  # 200 x 16 bytes of points + 32 x 10 x 4 bytes of analog a frame: 224 MB
  bytes=$(wc -c < "$file")
  if [ "$bytes" -lt 220000000 ] || [ "$bytes" -gt 230000000 ]; then
    echo "vs_ezc3d: $file is $bytes bytes, not ~224 MB: check c3dtool synth's options" >&2
    exit 1
  fi
  sync
fi
[ -f "$file" ] || { echo "vs_ezc3d: no file $file" >&2; exit 2; }

out=$(mktemp)
trap 'rm -f "$out" ${made:+"$made"}' EXIT INT TERM
{
  printf 'cpu %s\n' "$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)"
  printf 'cc %s\n' "$(${CC:-cc} --version 2>/dev/null | head -1)"
  printf 'cxx %s\n' "$("$cxx" --version 2>/dev/null | head -1)"
  printf 'ezc3d_commit %s\n' "${EZC3D_COMMIT:-unknown}"
  printf 'load_start %s\n' "$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo ?)"
  "$tool" bench "$file" --repeat "$repeat" --quiet
  "$bin" "$file" "$runs"
  printf 'load_end %s\n' "$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo ?)"
  "$sum" "$file"
} > "$out"
cat "$out"

# speedup and the value check, from the lines above
awk '
  { v[$1] = $2 }
  END {
    printf "speedup %.1f\n", v["ezc3d_read_ms"] / v["decode_ms"]
    bad = 0
    n = split("frames points channels subframes point_sum point_nan", k, " ")
    for (i = 1; i <= n; i++)
      if (v["ezc3d_" k[i]] != v["libc3d_" k[i]]) {
        printf "differs %s: ezc3d %s libc3d %s\n", k[i], v["ezc3d_" k[i]], v["libc3d_" k[i]]
        bad = 1
      }
    # ezc3d drops the sign of ANALOG:OFFSET: compare with libc3d read by that rule
    if (v["ezc3d_analog_sum"] != v["libc3d_analog_sum_ezc3d_rule"]) {
      printf "differs analog_sum: ezc3d %s libc3d (ezc3d rule) %s\n", \
        v["ezc3d_analog_sum"], v["libc3d_analog_sum_ezc3d_rule"]
      bad = 1
    }
    print "values_match", bad ? "no" : "yes"
    exit bad
  }' "$out"
