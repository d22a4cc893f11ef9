// Drops the custom sections "name" (function names, for debuggers) and "producers" (toolchain
// versions) from a WebAssembly file, in place. wasm-pack has no switch for wasm-bindgen's
// --remove-name-section; without the names the download is about a tenth smaller.
//
// Usage: node scripts/strip-wasm.mjs file.wasm
import { readFileSync, writeFileSync } from 'node:fs';

const DROPPED = new Set(['name', 'producers']);

/** An unsigned LEB128 at `at`: [value, the offset after it]. */
function leb(bytes, at) {
  let value = 0;
  let shift = 0;
  for (;;) {
    const b = bytes[at++];
    value += (b & 0x7f) * 2 ** shift;
    shift += 7;
    if (b < 0x80) return [value, at];
  }
}

const file = process.argv[2];
const bytes = readFileSync(file);
if (bytes.readUInt32LE(0) !== 0x6d736100) throw new Error(`${file} is not a WebAssembly module`);
const kept = [bytes.subarray(0, 8)];
let dropped = 0;
for (let at = 8; at < bytes.length; ) {
  const start = at;
  const id = bytes[at++];
  const [size, body] = leb(bytes, at);
  const end = body + size;
  let name = null;
  if (id === 0) {
    const [length, text] = leb(bytes, body);
    name = bytes.subarray(text, text + length).toString('utf8');
  }
  if (name !== null && DROPPED.has(name)) dropped += end - start;
  else kept.push(bytes.subarray(start, end));
  at = end;
}
const out = Buffer.concat(kept);
// The result must still be a module the engine accepts.
if (!WebAssembly.validate(out)) throw new Error(`${file}: stripping made an invalid module`);
writeFileSync(file, out);
console.log(`strip-wasm: ${file}: ${(dropped / 1024).toFixed(0)} KiB of names dropped, ${(out.length / 1024).toFixed(0)} KiB left`);
