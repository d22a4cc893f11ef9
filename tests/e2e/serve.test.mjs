// The static server: MIME types the browser insists on, and no way out of the served folder.

import assert from 'node:assert/strict';
import http from 'node:http';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { resolveInside, startServer } from '../../scripts/serve.mjs';

const dist = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'dist');
let srv;
before(async () => {
  srv = await startServer(dist, 0, { fallback: false });
});
after(() => new Promise((r) => srv.server.close(r)));

function get(rawPath) {
  return new Promise((resolve, reject) => {
    http
      .get({ host: '127.0.0.1', port: srv.port, path: rawPath }, (res) => {
        res.resume();
        res.on('end', () => resolve(res));
      })
      .on('error', reject);
  });
}

test('serves the page, modules and wasm with their MIME types', async () => {
  assert.match((await get('/')).headers['content-type'], /^text\/html/);
  assert.match((await get('/main.js')).headers['content-type'], /^text\/javascript/);
  assert.match((await get('/style.css')).headers['content-type'], /^text\/css/);
  assert.equal((await get('/pkg/slidelab_bg.wasm')).headers['content-type'], 'application/wasm');
  assert.equal((await get('/nothing-here.js')).statusCode, 404);
});

test('refuses paths that leave the served folder', async () => {
  for (const p of ['/../package.json', '/%2e%2e/package.json', '/..%2fpackage.json', '/pkg/../../Cargo.toml']) {
    const res = await get(p);
    assert.ok(res.statusCode === 403 || res.statusCode === 404, `${p} gave ${res.statusCode}`);
  }
  assert.equal(resolveInside('/srv/x', '/../etc/passwd'), '/srv/x/etc/passwd');
  assert.equal(resolveInside('/srv/x', '/%00'), null);
});
