#!/usr/bin/env bash
# Build SlideLab's page into dist/: the static files of www/ and the WebAssembly package in
# dist/pkg/. Any static web server can serve dist/ as it is.
#
# Runs the release build of the Rust crate for wasm32-unknown-unknown with cargo, then
# wasm-bindgen (--target web) to make the JavaScript glue. The route (rustup's wasm32 target or
# Debian's rustc-web with -Zbuild-std) is the one scripts/setup.sh chose and recorded.
#
# No packaging tool in between: cargo and the pinned wasm-bindgen work the same on both routes
# (wasm-pack, with Debian's toolchain, needs `--mode force` and tries to download tools).
set -euo pipefail

cd "$(dirname "$0")/.."
STATE=target/slidelab-setup.env
[ -f "$STATE" ] || { echo "build: run scripts/setup.sh first (npm start and npm test do)" >&2; exit 1; }
# shellcheck disable=SC1090
. "$STATE"
ROUTE=${SLIDELAB_WASM_ROUTE:-rustup}
START=$(date +%s)

echo "build: compiling the solver to WebAssembly (release, route: $ROUTE)"
case "$ROUTE" in
rustup)
    TARGET_DIR=target/wasm-rustup
    cargo build --lib --release --target wasm32-unknown-unknown --target-dir "$TARGET_DIR"
    ;;
debian)
    TARGET_DIR=target/wasm-debian
    PATH=/usr/bin:$PATH RUSTC_BOOTSTRAP=1 /usr/bin/cargo build --lib --release \
        --target wasm32-unknown-unknown -Zbuild-std=std,panic_abort --target-dir "$TARGET_DIR"
    ;;
*)
    echo "build: unknown route '$ROUTE' in $STATE; run scripts/setup.sh again" >&2
    exit 1
    ;;
esac

# The name section only serves debuggers; without it the download is about a fifth smaller.
# The TypeScript declarations (pkg/slidelab.d.ts) type the page's facade over the exports (www/solver.js).
echo "build: generating the JavaScript bindings (wasm-bindgen $(wasm-bindgen --version | awk '{print $2}'))"
rm -rf dist.tmp
mkdir -p dist.tmp
cp -R www/. dist.tmp/
rm -rf dist.tmp/pkg
# The Model panel shows the model description and verification table of docs/model.md.
if [ -f docs/model.md ]; then cp docs/model.md dist.tmp/model.md; fi
# Its equations are typeset here as MathML with Temml (an npm package of package.json); without
# it the panel shows them as TeX.
if [ -f docs/model.md ] && [ -d node_modules/temml ]; then
    node scripts/model-math.mjs docs/model.md dist.tmp/model-math.json
elif [ -f docs/model.md ]; then
    echo "build: node_modules/temml is missing (npm install): the Model panel shows its equations as TeX" >&2
fi
wasm-bindgen --target web --remove-name-section --remove-producers-section --out-dir dist.tmp/pkg \
    "$TARGET_DIR/wasm32-unknown-unknown/release/slidelab.wasm"
# The service worker caches this build's files under this build's version (offline use).
node scripts/stamp-sw.mjs dist.tmp
rm -rf dist
mv dist.tmp dist

WASM_BYTES=$(wc -c <dist/pkg/slidelab_bg.wasm)
echo "build: dist/ is ready ($(find dist -type f | wc -l) files, wasm $((WASM_BYTES / 1024)) KiB) in $(($(date +%s) - START)) s"
