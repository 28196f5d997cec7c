#!/bin/sh
# What the build and the tests need, checked and (as root with apt) installed.
#
#   tools/deps.sh run          what `make run` needs: compiler, make, CMake,
#                              and what c3dtool's optional formats link with
#   tools/deps.sh test         run's, plus the Python binding and every test's
#   tools/deps.sh ci           test's and viewer's, plus the sanitizer, fuzz and
#                              valgrind runs
#   tools/deps.sh viewer       what `make viewer` and its browser tests need:
#                              emscripten, node, npm, chromium
#   tools/deps.sh fingerprint  one line naming the optional parts present
#                              (the Makefile re-configures when it changes)
#
# A part is probed by what it provides (a command, a pkg-config module, a
# Python module, a header), not by its package name, so a part installed
# another way counts too.  When something is missing and we run as root with
# apt-get, the missing Debian packages are installed; otherwise one line
# names them with the apt-get command that would install them, and the build
# goes on with what it has.  Only a missing compiler, make or CMake is fatal.
# C3D_NO_INSTALL=1 never installs.  The Python interpreter probed is the one
# the build uses: $C3D_PYTHON, else /usr/bin/python3, else python3 on PATH.
set -u

target=${1:-test}
case $target in
  run|test|ci|viewer|fingerprint) ;;
  *) echo "usage: tools/deps.sh run|test|ci|viewer|fingerprint" >&2; exit 2 ;;
esac

if [ -n "${C3D_PYTHON:-}" ]; then
  py=$C3D_PYTHON
elif [ -x /usr/bin/python3 ]; then
  py=/usr/bin/python3
else
  py=python3
fi

have_cmd() { command -v "$1" >/dev/null 2>&1; }
have_pc() { have_cmd pkg-config && pkg-config --exists "$1" 2>/dev/null; }
have_py() { have_cmd "$py" && "$py" -c "import importlib.util as u, sys; sys.exit(0 if u.find_spec('$1') else 1)" 2>/dev/null; }
have_pyheaders() {
  have_cmd "$py" && "$py" -c "import os, sys, sysconfig; sys.exit(0 if os.path.isfile(os.path.join(sysconfig.get_paths()['include'], 'Python.h')) else 1)" 2>/dev/null
}
have_libc_headers() { have_cmd cc && printf '#include <stdio.h>\n' | cc -E - >/dev/null 2>&1; }
have_octave() { have_cmd octave-cli && have_cmd mkoctfile; }
have_fuzzer() {
  have_cmd clang || return 1
  t=$(mktemp -d) || return 1
  printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { (void)d; (void)n; return 0; }\n' >"$t/f.c"
  clang -fsanitize=fuzzer,address "$t/f.c" -o "$t/f" >/dev/null 2>&1
  s=$?
  rm -rf "$t"
  return $s
}

# part: probe | Debian packages | what lacks without it
# (one line a part; the first three are required by every target)
parts_required='
cc:have_cmd cc:gcc:the C compiler
libc:have_libc_headers:libc6-dev:the C library headers
make:have_cmd make:make:make
cmake:have_cmd cmake:cmake:CMake
'
parts_run='
pkg-config:have_cmd pkg-config:pkg-config:finding libmatio and librsvg
matio:have_pc matio:libmatio-dev:.mat export (c3dtool export --format mat)
rsvg:have_pc librsvg-2.0:librsvg2-dev:PNG plots (c3dtool plot -o FILE.png)
sqlite:have_pc sqlite3:libsqlite3-dev:the catalogue (c3dtool index, query)
'
parts_test='
python3:have_cmd '"$py"':python3:the c3dtool tests and the Python binding
python3-dev:have_pyheaders:python3-dev:the Python binding (Python.h)
numpy:have_py numpy:python3-numpy:the Python binding
pytest:have_py pytest:python3-pytest:the Python binding tests
pandas:have_py pandas:python3-pandas:the pandas tests
dask:have_py dask:python3-dask:the Dask tests
distributed:have_py distributed:python3-distributed:the Dask cluster tests
scipy:have_py scipy:python3-scipy:the .mat v5 checks
h5py:have_py h5py:python3-h5py:the .mat v7.3 checks
bash:have_cmd bash:bash:the completion tests
man:have_cmd man:man-db:the man page lint
groff:have_cmd groff:groff-base:the man page lint
dpkg-shlibdeps:have_cmd dpkg-shlibdeps:dpkg-dev:make deb and its test (package dependencies)
abidiff:have_cmd abidiff:abigail-tools:the ABI check against abi/libc3d.abi (abi_check)
clang-format:have_cmd clang-format:clang-format:the format check (format_check)
octave:have_octave:octave liboctave-dev:the MATLAB/Octave binding (make octave) and its tests
'
parts_viewer='
emcc:have_cmd emcc:emscripten:the WebAssembly build (make viewer)
node:have_cmd node:nodejs:the viewer build and its JS tests (make viewer)
npm:have_cmd npm:npm:the viewer'"'"'s npm dependencies (make viewer)
chromium:have_cmd chromium:chromium:the viewer'"'"'s headless browser tests
'
parts_ci='
clang:have_fuzzer:clang libclang-rt-14-dev:the fuzz targets (make fuzz)
valgrind:have_cmd valgrind:valgrind:the valgrind run
'

case $target in
  run) parts="$parts_required$parts_run" ;;
  test|fingerprint) parts="$parts_required$parts_run$parts_test" ;;
  viewer) parts="$parts_required$parts_viewer" ;;
  ci) parts="$parts_required$parts_run$parts_test$parts_viewer$parts_ci" ;;
esac

# Probes every part; sets missing_names, missing_packages, missing_required.
probe_all() {
  missing_names= missing_packages= missing_required= present=
  old_ifs=$IFS
  IFS='
'
  for line in $parts; do
    [ -n "$line" ] || continue
    name=${line%%:*}; rest=${line#*:}
    probe=${rest%%:*}; rest=${rest#*:}
    packages=${rest%%:*}
    IFS=$old_ifs
    # shellcheck disable=SC2086
    if $probe; then
      present="$present $name"
    else
      missing_names="$missing_names $name"
      missing_packages="$missing_packages $packages"
      case "$parts_required" in *"
$name:"*) missing_required="$missing_required $name" ;; esac
    fi
    IFS='
'
  done
  IFS=$old_ifs
}

probe_all

if [ "$target" = fingerprint ]; then
  echo "python=$py present:$present"
  exit 0
fi

can_install() {
  [ "${C3D_NO_INSTALL:-0}" != 1 ] && [ "$(id -u)" = 0 ] && have_cmd apt-get
}

if [ -n "$missing_packages" ] && can_install; then
  echo "deps: installing for make $target:$missing_packages"
  export DEBIAN_FRONTEND=noninteractive
  # shellcheck disable=SC2086
  if apt-get update -qq >/dev/null && apt-get install -y -qq --no-install-recommends $missing_packages >/dev/null; then
    probe_all
  else
    echo "deps: apt-get install failed" >&2
  fi
fi

if [ -n "$missing_names" ]; then
  echo "deps: make $target goes on without:$missing_names (probed with $py)" >&2
  printf '%s\n' "$parts" | while IFS= read -r line; do
    name=${line%%:*}
    [ -n "$name" ] || continue
    case " $missing_names " in *" $name "*) echo "deps:   $name: ${line##*:}" >&2 ;; esac
  done
  # the packages again: the first probe_all may have installed some
  pk=
  for n in $missing_names; do
    pk="$pk $(printf '%s\n' "$parts" | sed -n "s/^$n:[^:]*:\\([^:]*\\):.*/\\1/p")"
  done
  echo "deps: to install them: apt-get install$pk" >&2
fi

if [ -n "$missing_required" ]; then
  echo "deps: cannot build without:$missing_required" >&2
  exit 1
fi
exit 0
