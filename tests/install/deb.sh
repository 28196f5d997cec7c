#!/bin/sh
# make deb, then the packages unpacked into a scratch root (dpkg-deb -x, as
# dpkg would install them) and used from there: a program built against
# libc3d-dev with pkg-config and run against libc3d1, the c3dtool package's
# tool, man pages and completion, the python3-libc3d package imported.
#
# deb.sh SOURCE_DIR WORK_DIR CC EXAMPLE MKEXAMPLE CONSUMER_MAIN PYTHON
set -eu
srcdir=$1 work=$2 cc=$3 example=$4 mkexample=$5 consumer=$6 python=${7:-}

fail() { echo "deb test: FAIL: $*" >&2; exit 1; }
step() { echo "== $*"; }

for tool in dpkg-deb cpack pkg-config make; do
  command -v "$tool" >/dev/null 2>&1 || { echo "SKIP: make deb: no $tool (apt-get install dpkg-dev pkg-config)"; exit 77; }
done
rm -rf "$work"
mkdir -p "$work"

step "make deb"
make -s -C "$srcdir" deb DEB_BUILD="$work/build" DEPS=0 >"$work/deb.log" 2>&1 \
  || { tail -30 "$work/deb.log"; fail "make deb"; }
pkgs=$work/build/packages
for p in libc3d1 libc3d-dev c3dtool; do
  ls "$pkgs/${p}_"*.deb >/dev/null 2>&1 || fail "no $p package in $pkgs"
done
dep=$(dpkg-deb -f "$pkgs"/libc3d-dev_*.deb Depends)
case $dep in *libc3d1*) ;; *) fail "libc3d-dev does not depend on libc3d1 ($dep)" ;; esac

step "unpack into a scratch root"
root=$work/root
for d in "$pkgs"/*.deb; do dpkg-deb -x "$d" "$root" || fail "dpkg-deb -x $d"; done
pc=$(find "$root/usr/lib" -name libc3d.pc | head -n 1)
[ -n "$pc" ] || fail "no libc3d.pc in the -dev package"
libdir=$(dirname "$(dirname "$pc")")
[ -f "$root/usr/include/c3d.h" ] || fail "no /usr/include/c3d.h"
ls "$libdir"/libc3d.so.* >/dev/null 2>&1 || fail "no libc3d.so.N in $libdir"
grep -q '^prefix=/usr$' "$pc" || fail "libc3d.pc prefix is not /usr"
grep -q rpath "$pc" && fail "libc3d.pc of a /usr install carries an rpath"

step "a program against the packages"
cflags=$(PKG_CONFIG_SYSROOT_DIR=$root PKG_CONFIG_LIBDIR=$(dirname "$pc") pkg-config --cflags libc3d)
libs=$(PKG_CONFIG_SYSROOT_DIR=$root PKG_CONFIG_LIBDIR=$(dirname "$pc") pkg-config --libs libc3d)
# shellcheck disable=SC2086
"$cc" -std=c11 -Wall -Werror $cflags "$consumer" -o "$work/prog" $libs || fail "compile ($cflags $libs)"
"$mkexample" "$example" || fail mkexample
LD_LIBRARY_PATH=$libdir "$work/prog" "$example" || fail "program against libc3d1"

step "c3dtool package"
"$root/usr/bin/c3dtool" info "$example" | grep -q '^frames: ' || fail "c3dtool info"
[ -f "$root/usr/share/man/man1/c3dtool-export.1" ] || fail "no man pages"
[ -f "$root/usr/share/bash-completion/completions/c3dtool" ] || fail "no bash completion"

if ls "$pkgs"/python3-libc3d_*.deb >/dev/null 2>&1; then
  step "python3-libc3d package"
  [ -n "$python" ] || fail "no interpreter given"
  PYTHONPATH=$root/usr/lib/python3/dist-packages "$python" -c "
import sys, libc3d
assert libc3d.__file__.startswith(sys.argv[1]), libc3d.__file__
assert libc3d.open(sys.argv[2]).points.shape[0] > 0
" "$root" "$example" || fail "import libc3d from the package"
fi
echo "deb test: ok ($(ls "$pkgs" | tr '\n' ' '))"
