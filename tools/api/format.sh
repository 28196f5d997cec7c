#!/bin/sh
# The one C dialect (.clang-format) over the project's C sources.
#   tools/api/format.sh check [SRCDIR]   lists the files that differ; exit 1
#   tools/api/format.sh apply [SRCDIR]   rewrites them
set -u
mode=${1:-check}; src=${2:-$(dirname "$0")/../..}
command -v clang-format >/dev/null 2>&1 || { echo "SKIP: clang-format not found (apt-get install clang-format)"; exit 77; }
cd "$src" || exit 1
files=$(git ls-files 'src/*.[ch]' 'include/*.h' 'tools/*.[ch]' 'python/src/*.[ch]' 'fuzz/*.[ch]' \
        'bench/*.[ch]' 'examples/*.[ch]' 'tests/*.[ch]' 'matlab/*.[ch]' 'viewer/*.[ch]' 2>/dev/null)
[ -n "$files" ] || files=$(find src include tools python/src fuzz bench examples tests -name '*.[ch]' 2>/dev/null)
case $mode in
  apply)
    # shellcheck disable=SC2086
    clang-format -i --style=file $files && echo "formatted $(echo $files | wc -w) files" ;;
  check)
    # one clang-format process over every file; each file that would change
    # is named in its diagnostics
    # shellcheck disable=SC2086
    out=$(clang-format --dry-run --Werror --style=file $files 2>&1)
    if [ $? -ne 0 ]; then
      echo "$out" | sed -n 's/^\([^: ]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/not formatted: \1/p' | sort -u
      echo "FAIL: files differ from .clang-format (tools/api/format.sh apply)"; exit 1
    fi
    echo "ok: $(echo $files | wc -w) files in the project's format" ;;
  *) echo "usage: format.sh check|apply [SRCDIR]" >&2; exit 2 ;;
esac
