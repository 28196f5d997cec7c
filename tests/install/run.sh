#!/bin/sh
# Install the build tree into a temporary prefix (and a DESTDIR staging
# area), then build and run a tiny program against the installed copy with
# pkg-config and with find_package(libc3d); the program built with
# pkg-config's flags runs without LD_LIBRARY_PATH (the flags carry an rpath
# outside the system's directories); the installed c3dtool and Python
# package work from there; make uninstall removes every installed file.
#
# run.sh BUILD_DIR WORK_DIR CMAKE CC PKG_CONFIG CONSUMER_SRC SANITIZE EXAMPLE MKEXAMPLE
#        SOURCE_DIR PYTHON
set -eu
build=$1 work=$2 cmake=$3 cc=$4 pkgconfig=$5 src=$6 sanitize=$7 example=$8 mkexample=$9
shift 9
srcdir=$1 python=${2:-}

fail() { echo "install test: FAIL: $*" >&2; exit 1; }
step() { echo "== $*"; }

rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

step "cmake --install into $prefix"
"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
# what make install keeps for make uninstall (tested last)
mkdir -p "$work/ubuild"
cp "$build/install_manifest.txt" "$work/ubuild/installed-files.txt"

libdir=
for d in lib lib64 lib/*-linux-gnu*; do
  [ -f "$prefix/$d/pkgconfig/libc3d.pc" ] && libdir=$prefix/$d && break
done
[ -n "$libdir" ] || fail "libc3d.pc not installed under $prefix/lib*/pkgconfig"
for f in "$prefix/include/c3d.h" "$libdir/libc3d.a" "$libdir/libc3d.so" \
         "$libdir/cmake/libc3d/libc3dConfig.cmake" \
         "$libdir/cmake/libc3d/libc3dConfigVersion.cmake"; do
  [ -e "$f" ] || fail "missing $f"
done
if [ -x "$build/c3dtool" ]; then
  [ -x "$prefix/bin/c3dtool" ] || fail "c3dtool built but not installed"
fi
grep -q "^prefix=$prefix\$" "$libdir/pkgconfig/libc3d.pc" || {
  cat "$libdir/pkgconfig/libc3d.pc"; fail "libc3d.pc does not record prefix $prefix"; }

step "DESTDIR staging"
DESTDIR=$work/stage "$cmake" --install "$build" --prefix /opt/c3d >/dev/null || fail "DESTDIR install"
[ -f "$work/stage/opt/c3d/include/c3d.h" ] || fail "DESTDIR not honoured (no stage/opt/c3d/include/c3d.h)"

"$mkexample" "$example" || fail "mkexample"

san_flags=
[ -n "$sanitize" ] && san_flags="-fsanitize=$sanitize -fno-omit-frame-pointer"

step "find_package(libc3d)"
"$cmake" -S "$src" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_C_FLAGS="$san_flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$san_flags" >"$work/cmake.log" 2>&1 || { cat "$work/cmake.log"; fail "configure consumer"; }
"$cmake" --build "$work/cmake-build" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "build consumer"; }
"$work/cmake-build/consumer_shared" "$example" || fail "consumer_shared (libc3d::c3d)"
"$work/cmake-build/consumer_static" "$example" || fail "consumer_static (libc3d::c3d_static)"

if [ -z "$pkgconfig" ] || ! command -v "$pkgconfig" >/dev/null 2>&1; then
  echo "SKIP: pkg-config part of the install test (pkg-config not found)"
  exit 77
fi
step "pkg-config libc3d"
export PKG_CONFIG_PATH="$libdir/pkgconfig"
cflags=$("$pkgconfig" --cflags libc3d) || fail "pkg-config --cflags"
libs=$("$pkgconfig" --libs libc3d) || fail "pkg-config --libs"
# shellcheck disable=SC2086
"$cc" -std=c11 -Wall -Werror $san_flags $cflags "$src/main.c" -o "$work/pc-consumer" $libs \
  || fail "compile with pkg-config flags ($cflags $libs)"
env -u LD_LIBRARY_PATH "$work/pc-consumer" "$example" \
  || fail "pc-consumer does not run without LD_LIBRARY_PATH (pkg-config --libs: $libs)"

step "installed c3dtool"
if [ -x "$prefix/bin/c3dtool" ]; then
  "$prefix/bin/c3dtool" info "$example" | grep -q '^frames: ' || fail "installed c3dtool info"
  [ -f "$prefix/share/bash-completion/completions/c3dtool" ] || fail "no bash completion installed"
  # the viewer page of c3dtool view, when make viewer built it
  if [ -f "$build/viewer/index.html" ]; then
    cmp -s "$build/viewer/index.html" "$prefix/share/libc3d/viewer/index.html" \
      || fail "viewer built but share/libc3d/viewer/index.html not installed"
    C3D_VIEWER_DIR=$prefix/share/libc3d/viewer "$prefix/bin/c3dtool" view "$example" -o "$work/view.html" \
      || fail "installed c3dtool view"
    grep -q 'id="c3d-trial"' "$work/view.html" || fail "view wrote no viewer page"
  fi
fi

pkgdir=$(find "$prefix/lib" -path '*-packages/libc3d/__init__.py' 2>/dev/null | head -n 1)
if [ -n "$pkgdir" ]; then
  step "installed Python package"
  [ -n "$python" ] || fail "Python package installed but no interpreter given"
  PYTHONPATH=$(dirname "$(dirname "$pkgdir")") "$python" -c "
import sys, libc3d
assert libc3d.__file__.startswith(sys.argv[1]), libc3d.__file__
f = libc3d.open(sys.argv[2])
assert f.points.shape[0] > 0
" "$prefix" "$example" || fail "import libc3d from $pkgdir"
fi

step "make uninstall"
make -s -C "$srcdir" uninstall BUILD="$work/ubuild" >"$work/uninstall.log" 2>&1 \
  || { cat "$work/uninstall.log"; fail "make uninstall"; }
left=$(find "$prefix" -type f -o -type l | head -n 5)
[ -z "$left" ] || fail "make uninstall left: $left"
echo "install test: ok"
