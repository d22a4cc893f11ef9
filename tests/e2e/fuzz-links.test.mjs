// A short smoke run of the share-link fuzzer (scripts/fuzz-links.mjs; `npm run fuzz:links` runs
// it for two minutes): every seed link decodes, and 5 s of mutated fragments find nothing.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { decodeLikeThePage, fuzzLinks, loadCorpus } from '../../scripts/fuzz-links.mjs';
import { decodeFragment } from '../../www/share.js';

test('every seed link decodes to its preset', async () => {
  const { presets, links } = loadCorpus();
  assert.ok(links.length >= 20, `${links.length} seed links`);
  for (const l of links) {
    const d = await decodeFragment(l);
    assert.ok(Object.hasOwn(presets, d.presetId), d.presetId);
    await decodeLikeThePage(l, presets);
  }
});

test('the link fuzzer finds nothing in a 5 s smoke run', async (t) => {
  const r = await fuzzLinks({ seconds: 5 });
  const line = `fuzz-links smoke: ${r.executions} executions in ${(r.ms / 1000).toFixed(1)} s (seed ${r.seed})`;
  t.diagnostic(line);
  console.log(line);
  assert.equal(r.failed, false, `finding: ${r.error}\nfragment: ${String(r.counterexample).slice(0, 400)}`);
  assert.ok(r.executions > 100, `only ${r.executions} executions`);
});
