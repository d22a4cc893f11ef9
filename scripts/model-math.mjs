// The Model panel's equations as MathML, made at build time: every $…$ (inline) and $$…$$
// (display) TeX span of docs/model.md is typeset with Temml into MathML, and the map
// {"TeX": "<math>…</math>"} is written as JSON beside the page's copy of the document. The
// page (www/markdown.js) puts each equation's MathML where its TeX stands; without the map it
// shows the TeX as code. A TeX error fails the build, naming the equation.
//
//   node scripts/model-math.mjs docs/model.md dist.tmp/model-math.json
import fs from 'node:fs';
import temml from 'temml';

const [src, out] = process.argv.slice(2);
if (!src || !out) {
  console.error('usage: node scripts/model-math.mjs <model.md> <out.json>');
  process.exit(2);
}

/** Every math span of a Markdown text outside code spans: [{tex, display}]. */
export function mathSpans(text) {
  const spans = [];
  const noCode = text.replace(/`[^`\n]*`/g, (m) => ' '.repeat(m.length));
  for (const m of noCode.matchAll(/\$\$([^$]+)\$\$|\$([^$\n]+)\$/g)) {
    if (m[1] !== undefined) spans.push({ tex: m[1].trim(), display: true });
    else spans.push({ tex: m[2].trim(), display: false });
  }
  return spans;
}

const map = {};
for (const { tex, display } of mathSpans(fs.readFileSync(src, 'utf8'))) {
  const key = `${display ? 'display' : 'inline'}:${tex}`;
  if (map[key]) continue;
  try {
    map[key] = temml.renderToString(tex, { displayMode: display, throwOnError: true, xml: true });
  } catch (e) {
    console.error(`model-math: cannot typeset $${tex}$: ${e.message}`);
    process.exit(1);
  }
}
fs.writeFileSync(out, `${JSON.stringify(map)}\n`);
console.log(`model-math: ${Object.keys(map).length} equations typeset as MathML`);
