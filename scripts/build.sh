#!/usr/bin/env bash
# Build SlideLab's page into dist/: the static files of www/ and the solver in dist/pkg/. Any
# static web server can serve dist/ as it is.
#
# The solver is the npm package that scripts/package.sh builds into pkg/ (wasm-pack, or on
# Debian's route cargo and wasm-bindgen directly): the page loads that same WebAssembly and
# glue, so the page, the package and its users run one build of the solver.
set -euo pipefail

cd "$(dirname "$0")/.."
START=$(date +%s)

bash scripts/package.sh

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
# The page needs the module, its glue and (for type-checking the facade, www/solver.js) the
# declarations; not the package's README and package.json.
mkdir -p dist.tmp/pkg
cp pkg/slidelab_bg.wasm pkg/slidelab.js pkg/slidelab.d.ts pkg/slidelab_bg.wasm.d.ts dist.tmp/pkg/
# The service worker caches this build's files under this build's version (offline use).
node scripts/stamp-sw.mjs dist.tmp
rm -rf dist
mv dist.tmp dist

WASM_BYTES=$(wc -c <dist/pkg/slidelab_bg.wasm)
echo "build: dist/ is ready ($(find dist -type f | wc -l) files, wasm $((WASM_BYTES / 1024)) KiB) in $(($(date +%s) - START)) s"
