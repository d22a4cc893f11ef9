#!/usr/bin/env bash
# Build the solver as an npm package in pkg/: the WebAssembly, its JavaScript glue (ES module,
# for browsers and Node) and TypeScript declarations whose case, summary and result types come
# from the Rust serde types. `npm run package` runs it; `npm publish pkg/` would publish it.
# The page is built from this same package (scripts/build.sh copies it into dist/pkg/), so
# there is one build of the solver.
#
# On rustup's route it uses wasm-pack ($WASM_PACK, or wasm-pack on PATH, or ~/.cargo/bin/wasm-pack)
# with the wasm-bindgen on PATH (the version pinned in Cargo.toml, which scripts/setup.sh
# installs). On Debian's route (rustc-web, see scripts/setup.sh) wasm-pack cannot drive the
# compiler without downloading tools, so the same two steps it takes (cargo for
# wasm32-unknown-unknown, then wasm-bindgen --target web) run directly; the package is the same.
set -euo pipefail
cd "$(dirname "$0")/.."
START=$(date +%s)
STATE=target/slidelab-setup.env
[ -f "$STATE" ] || { echo "package: run scripts/setup.sh first (npm start and npm test do)" >&2; exit 1; }
# shellcheck disable=SC1090
. "$STATE"
ROUTE=${SLIDELAB_WASM_ROUTE:-rustup}

case "$ROUTE" in
rustup)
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
    ;;
debian)
    echo "package: building with Debian's cargo and wasm-bindgen $(wasm-bindgen --version | awk '{print $2}')"
    PATH=/usr/bin:$PATH RUSTC_BOOTSTRAP=1 /usr/bin/cargo build --lib --release \
        --target wasm32-unknown-unknown -Zbuild-std=std,panic_abort --target-dir target/wasm-debian
    rm -rf pkg
    wasm-bindgen --target web --out-dir pkg --out-name slidelab \
        target/wasm-debian/wasm32-unknown-unknown/release/slidelab.wasm
    node -e 'const c = require("fs").readFileSync("Cargo.toml", "utf8");
const field = (k) => c.match(new RegExp(`^${k} = "(.*)"`, "m"))[1];
const p = { name: field("name"), version: field("version"), description: field("description"),
  license: field("license"), type: "module", main: "slidelab.js", types: "slidelab.d.ts" };
require("fs").writeFileSync("pkg/package.json", JSON.stringify(p, null, 2));'
    ;;
*)
    echo "package: unknown route '$ROUTE' in $STATE; run scripts/setup.sh again" >&2
    exit 1
    ;;
esac
# The name section only serves debuggers; without it the download is about a tenth smaller.
node scripts/strip-wasm.mjs pkg/slidelab_bg.wasm

# The package's entries over the glue (src/wasm/js/: the Node entry loads the WebAssembly on
# import; both wrap errors, hide the test hook and add the one-call studies), and the glue's
# declarations split: the types without the DOM (both entries), the charts (browser only), and
# neither its raw init nor debugPanic, which stay with the page (www/ imports slidelab.js).
cp src/wasm/js/*.js src/wasm/js/*.d.ts pkg/
node - <<'JS'
const fs = require('node:fs');
const dts = fs.readFileSync('pkg/slidelab.d.ts', 'utf8');
const body = dts.slice(0, dts.indexOf('export type InitInput'));
// Declarations are separated by blank lines, each with its doc comment.
const blocks = body.split(/\n\s*\n/);
const isChart = (b) => /^export class (ChartView|HeatMap|LineChart) /m.test(b);
const isHidden = (b) => /^export function (debugPanic|start)\(/m.test(b);
const names = (re) => [...body.matchAll(re)].map((m) => m[1]);
const typeNames = names(/^export (?:interface|type) (\w+)/gm);
// Classes declare `[Symbol.dispose]()` (explicit resource management, `using`): ES2022's lib
// has no Symbol.dispose, so it is declared here as lib.esnext.disposable and @types/node do.
const disposable = 'declare global {\n    interface SymbolConstructor {\n        readonly dispose: unique symbol;\n    }\n}\n';
fs.writeFileSync('pkg/types.d.ts', `${disposable}\n${blocks.filter((b) => !isChart(b) && !isHidden(b)).join('\n\n')}\n`);
const charts = blocks.filter(isChart).join('\n\n');
const used = typeNames.filter((n) => new RegExp(`\\b${n}\\b`).test(charts));
const imports = used.length ? `import type { ${used.join(', ')} } from './types.js';\n\n` : '';
fs.writeFileSync('pkg/charts.d.ts', `${imports}${charts}\n`);
JS

# The package's own README (not the repository's), and the fields a user of it needs.
cp docs/package/README.md pkg/README.md
cp LICENSE pkg/LICENSE
node - <<'JS'
const fs = require('node:fs');
const p = JSON.parse(fs.readFileSync('pkg/package.json', 'utf8'));
p.keywords = ['drilling', 'drillstring', 'friction', 'webassembly', 'simulation'];
p.files = [
  'slidelab_bg.wasm',
  'slidelab.js',
  'slidelab.d.ts',
  'api.js',
  'core.js',
  'api.d.ts',
  'index.js',
  'index.d.ts',
  'node.js',
  'node.d.ts',
  'search-worker.js',
  'search-worker-web.js',
  'types.d.ts',
  'charts.d.ts',
  'README.md',
  'LICENSE',
];
// The Node the repository itself asks for (package.json), which runs the glue and its SIMD.
p.engines = { node: '>=18' };
// Node gets the entry that loads itself; browsers and bundlers the one with `await init()`.
// The glue (slidelab.js) is not exported: its raw init and test hook are the page's alone.
p.main = 'node.js';
p.types = 'index.d.ts';
p.exports = {
  '.': {
    node: { types: './node.d.ts', default: './node.js' },
    default: { types: './index.d.ts', default: './index.js' },
  },
  './slidelab_bg.wasm': './slidelab_bg.wasm',
  './package.json': './package.json',
};
delete p.sideEffects;
fs.writeFileSync('pkg/package.json', `${JSON.stringify(p, null, 2)}\n`);
JS
rm -f pkg/.gitignore
kib() { echo "$(($(wc -c <"$1") / 1024)) KiB"; }
echo "package: pkg/ is ready in $(($(date +%s) - START)) s: wasm $(kib pkg/slidelab_bg.wasm), JS $(kib pkg/slidelab.js), types $(kib pkg/slidelab.d.ts)"
