#!/usr/bin/env bash
# The code's gates, run by npm test before the tests: Rust formatting, clippy with warnings as
# errors on every target (the browser binding included, compiled for wasm32), and Biome's
# formatter and linter over the JavaScript.
set -euo pipefail
cd "$(dirname "$0")/.."
STATE=target/slidelab-setup.env
[ -f "$STATE" ] || { echo "lint: run scripts/setup.sh first (npm test does)" >&2; exit 1; }
# shellcheck disable=SC1090
. "$STATE"

echo "lint: cargo fmt --check"
cargo fmt --check

echo "lint: cargo clippy --all-targets (native)"
cargo clippy --release --all-targets --quiet -- -D warnings

# src/wasm/ is compiled only for wasm32; check it there too.
case "${SLIDELAB_WASM_ROUTE:-rustup}" in
rustup)
    echo "lint: cargo clippy --lib (wasm32, the browser binding)"
    cargo clippy --release --lib --quiet --target wasm32-unknown-unknown --target-dir target/wasm-rustup -- -D warnings
    ;;
*)
    # Debian's Rust for WebAssembly has no clippy; the build compiles src/wasm/ with warnings shown.
    echo "lint: no clippy for wasm32 on the ${SLIDELAB_WASM_ROUTE} route; scripts/build.sh compiles the browser binding"
    ;;
esac

echo "lint: biome ci www scripts tests src/wasm/js"
npx --no-install biome ci www scripts tests src/wasm/js
echo "lint: clean"
