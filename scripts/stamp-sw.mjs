// Stamp the service worker of a built page: its version is a hash of every file of the build
// (names and contents), and its list of files is every other file of the build, so that a new
// build is a new cache and one build's files are cached together.
//
//   node scripts/stamp-sw.mjs DIR     (scripts/build.sh runs it on the build's folder)
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';

const dir = process.argv[2];
if (!dir) {
  console.error('usage: node scripts/stamp-sw.mjs DIR');
  process.exit(64);
}
const swPath = path.join(dir, 'sw.js');

/** Every file under `root`, as sorted paths relative to it with forward slashes. */
function buildFiles(root) {
  const out = [];
  const walk = (rel) => {
    for (const e of fs.readdirSync(path.join(root, rel), { withFileTypes: true })) {
      const r = rel ? `${rel}/${e.name}` : e.name;
      if (e.isDirectory()) walk(r);
      else if (e.isFile()) out.push(r);
    }
  };
  walk('');
  return out.sort();
}

const all = buildFiles(dir);
const files = all.filter((f) => f !== 'sw.js');
const hash = crypto.createHash('sha256');
// The service worker's own source (before stamping) counts too: a change to it is a new build.
for (const f of all) {
  hash.update(`${f}\0`);
  hash.update(
    crypto
      .createHash('sha256')
      .update(fs.readFileSync(path.join(dir, f)))
      .digest(),
  );
}
const version = hash.digest('hex').slice(0, 16);
const src = fs.readFileSync(swPath, 'utf8');
if (!src.includes('__SLIDELAB_BUILD_VERSION__') || !src.includes("['__SLIDELAB_BUILD_FILES__']")) {
  console.error(`${swPath} has no placeholders to stamp (stamped already?)`);
  process.exit(1);
}
// The page's own address is cached too, as the page fetches it on a reload.
const list = ['./', ...files].map((f) => JSON.stringify(f)).join(', ');
fs.writeFileSync(swPath, src.replace('__SLIDELAB_BUILD_VERSION__', version).replace("['__SLIDELAB_BUILD_FILES__']", `[${list}]`));
console.log(`build: service worker stamped with version ${version} (${files.length + 1} files)`);
