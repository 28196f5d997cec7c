#!/bin/sh
# ctest driver of the viewer's node tests; SKIP (77) when what they need
# is absent: node, the built viewer (make viewer), chromium, the samples.
#   sh viewer/test/run.sh api|page C3DTOOL SAMPLES VIEWER_BUILD
set -u
kind=$1 tool=$2 samples=${C3D_SAMPLES:-$3} built=$4
here=$(cd "$(dirname "$0")" && pwd)
skip() { echo "SKIP: $*"; exit 77; }

command -v node >/dev/null 2>&1 || skip "node not found (tools/deps.sh viewer)"
[ -f "$built/index.html" ] && [ -f "$built/package/c3d.js" ] || skip "viewer not built in $built (make viewer)"
[ -d "$samples" ] || skip "no sample files at $samples (set C3D_SAMPLES)"
export C3DTOOL=$tool C3D_SAMPLES=$samples C3D_JS=$built/package/c3d.js C3D_VIEWER_DIR=$built
tarball=$(ls "$built"/libc3d-*.tgz 2>/dev/null | head -1)
if [ -n "$tarball" ] && command -v npm >/dev/null 2>&1; then export C3D_TARBALL=$tarball; fi
case $kind in
  page)
    CHROMIUM=${CHROMIUM:-$(command -v chromium || true)}
    [ -n "$CHROMIUM" ] || skip "chromium not found (tools/deps.sh viewer)"
    [ -d "$here/../node_modules/puppeteer-core" ] || skip "puppeteer-core not installed (make viewer runs npm ci)"
    export CHROMIUM
    exec node --test --test-reporter=spec "$here/page.test.mjs" ;;
  api)
    exec node --test --test-reporter=dot "$here/api.test.mjs" ;;
  *) echo "usage: run.sh api|page C3DTOOL SAMPLES VIEWER_BUILD" >&2; exit 2 ;;
esac
