#!/bin/sh
# Builds the browser viewer and the JS package into OUT (make viewer):
#   OUT/c3d_wasm.cjs   libc3d + viewer/wasm/c3d_wasm.c by emcc, the WASM
#                      inside as base64 (one file for node and browsers)
#   OUT/index.html     the page, self-contained: its script and style
#                      inline, no request to any network (c3dtool view
#                      copies it with a trial inside)
#   OUT/package/       the JS library as an npm package (c3d.js for node
#                      and bundlers, c3d.browser.js one ES module), and
#   OUT/libc3d-VERSION.tgz  made from it by npm pack
# Needs emcc (Debian's emscripten), node and npm; the npm dependencies are
# installed from viewer/package-lock.json by npm ci (once).
#
#   sh viewer/build.sh OUT
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
out=${1:?usage: viewer/build.sh OUT}
mkdir -p "$out"
out=$(cd "$out" && pwd)

for tool in emcc node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "viewer: $tool not found; install emscripten, nodejs and npm (tools/deps.sh viewer)" >&2
    exit 1
  fi
done

# Debian's emcc runs its JS optimiser with the system node: a node from
# another source does not look in Debian's module folder for acorn.
NODE_PATH=${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs
export NODE_PATH

wasm=$out/c3d_wasm.cjs
newer=$(find "$root/src" "$root/include" "$here/wasm" -newer "$wasm" -name '*.[ch]' 2>/dev/null | head -1)
if [ ! -f "$wasm" ] || [ -n "$newer" ]; then
  echo "viewer: emcc -> $wasm"
  # 2 GB at most: exported pointers stay below 2^31 (JS reads them signed)
  emcc -O2 -std=c11 -Wall -Wextra -Wpedantic ${C3D_WASM_CFLAGS:-} \
    -I"$root/include" -I"$root/src" -D_POSIX_C_SOURCE=200809L \
    "$root"/src/*.c "$here/wasm/c3d_wasm.c" -o "$out/c3d_wasm.js" \
    -sMODULARIZE=1 -sEXPORT_NAME=createC3DModule -sSINGLE_FILE=1 \
    -sENVIRONMENT=web,node -sFILESYSTEM=0 -sALLOW_MEMORY_GROWTH=1 \
    -sMAXIMUM_MEMORY=2GB -sEXPORTED_RUNTIME_METHODS=UTF8ToString
  mv "$out/c3d_wasm.js" "$wasm"
fi
cp "$wasm" "$here/js/c3d_wasm.cjs"

cd "$here"
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "viewer: npm ci"
  npm ci --no-audit --no-fund
fi

echo "viewer: esbuild -> $out/index.html"
./node_modules/.bin/esbuild src/main.js --bundle --minify --format=iife \
  --platform=browser --target=es2020 --external:fs --external:path \
  --outfile="$out/viewer.js" --log-level=warning
node page.mjs "$here/src/index.html" "$out/viewer.js" "$out/viewer.css" "$out/index.html"

# the npm package: the library, its types and the module
pkg=$out/package
rm -rf "$pkg"
mkdir -p "$pkg"
cp js/c3d.js js/c3d.d.ts js/package.json js/README.md "$pkg/"
cp "$wasm" "$pkg/c3d_wasm.cjs"
# for browsers without a bundler (<script type="module">): one ES module
# with the module inside; node takes c3d.js (package.json "exports")
./node_modules/.bin/esbuild js/c3d.js --bundle --format=esm --platform=browser \
  --target=es2020 --external:fs --external:path --outfile="$pkg/c3d.browser.js" --log-level=warning
(cd "$out" && npm pack ./package --silent >/dev/null)
echo "viewer: built $out (index.html, $(cd "$out" && ls libc3d-*.tgz))"
