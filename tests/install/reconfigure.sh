#!/bin/sh
# tools/configure.sh (what every make runs first) configures again by itself
# when an optional dependency goes away or comes back: libmatio hidden from
# pkg-config (PKG_CONFIG_LIBDIR pointing at an empty folder) turns the .mat
# export off at the next configure, and back on when it is visible again;
# with nothing changed, no configure runs.
#
# reconfigure.sh SOURCE_DIR WORK_DIR
set -eu
srcdir=$1 work=$2
fail() { echo "reconfigure test: FAIL: $*" >&2; exit 1; }
if ! command -v pkg-config >/dev/null 2>&1 || ! pkg-config --exists matio; then
  echo "SKIP: reconfigure test: needs libmatio through pkg-config (apt-get install libmatio-dev)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/empty-pc"
build=$work/build
matio() { sed -n 's/^C3D_HAVE_MATIO:INTERNAL=//p' "$build/CMakeCache.txt"; }

sh "$srcdir/tools/configure.sh" "$build" Release -DC3D_BUILD_TESTS=OFF -DC3D_BUILD_BENCH=OFF \
  >"$work/1.log" 2>&1 || { cat "$work/1.log"; fail "first configure"; }
[ "$(matio)" = ON ] || fail "libmatio present but C3D_HAVE_MATIO=$(matio)"

out=$(sh "$srcdir/tools/configure.sh" "$build" Release 2>&1) || fail "second configure"
[ -z "$out" ] || fail "nothing changed, yet configure ran: $out"

PKG_CONFIG_LIBDIR=$work/empty-pc sh "$srcdir/tools/configure.sh" "$build" Release \
  >"$work/3.log" 2>&1 || { cat "$work/3.log"; fail "configure without libmatio"; }
grep -q 'optional parts changed' "$work/3.log" || fail "libmatio gone: no new configure"
[ "$(matio)" = OFF ] || fail "libmatio gone but C3D_HAVE_MATIO=$(matio)"

sh "$srcdir/tools/configure.sh" "$build" Release >"$work/4.log" 2>&1 \
  || { cat "$work/4.log"; fail "configure with libmatio back"; }
[ "$(matio)" = ON ] || fail "libmatio back but C3D_HAVE_MATIO=$(matio)"
echo "reconfigure test: ok"
