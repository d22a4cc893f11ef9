#!/usr/bin/env bash
# Build the solver as an npm package in pkg/: the WebAssembly, its JavaScript glue (ES module,
# for browsers and Node) and TypeScript declarations whose case, summary and result types come
# from the Rust serde types. `npm run package` runs it; `npm publish pkg/` would publish it.
#
# Uses wasm-pack ($WASM_PACK, or wasm-pack on PATH, or ~/.cargo/bin/wasm-pack) with the
# wasm-bindgen on PATH (the version pinned in Cargo.toml, which scripts/setup.sh installs), and
# the same target folder as scripts/build.sh, so a build of the page and of the package share
# one compile. The page's own build (dist/pkg/) is unchanged by this.
set -euo pipefail
cd "$(dirname "$0")/.."
START=$(date +%s)

WP=${WASM_PACK:-$(command -v wasm-pack || true)}
[ -n "$WP" ] || WP="$HOME/.cargo/bin/wasm-pack"
[ -x "$WP" ] || {
    echo "package: wasm-pack is not installed: cargo install wasm-pack (or set WASM_PACK=/path/to/wasm-pack)" >&2
    exit 1
}

echo "package: building with $("$WP" --version)"
# --mode no-install: use the wasm-bindgen on PATH, never download one.
"$WP" --quiet build --release --target web --mode no-install --out-dir pkg --out-name slidelab \
    -- --target-dir target/wasm-rustup

# The package's own README (not the repository's), and the fields a user of it needs.
cp docs/package/README.md pkg/README.md
node - <<'JS'
const fs = require('node:fs');
const p = JSON.parse(fs.readFileSync('pkg/package.json', 'utf8'));
p.keywords = ['drilling', 'drillstring', 'friction', 'webassembly', 'simulation'];
p.files = ['slidelab_bg.wasm', 'slidelab.js', 'slidelab.d.ts', 'README.md'];
p.exports = {
  '.': { types: './slidelab.d.ts', default: './slidelab.js' },
  './slidelab_bg.wasm': './slidelab_bg.wasm',
  './package.json': './package.json',
};
delete p.sideEffects;
fs.writeFileSync('pkg/package.json', `${JSON.stringify(p, null, 2)}\n`);
JS
rm -f pkg/.gitignore
kib() { echo "$(($(wc -c <"$1") / 1024)) KiB"; }
echo "package: pkg/ is ready in $(($(date +%s) - START)) s: wasm $(kib pkg/slidelab_bg.wasm), JS $(kib pkg/slidelab.js), types $(kib pkg/slidelab.d.ts)"
