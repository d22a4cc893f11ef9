// The browser entry: `await init()` first. Charts draw on a canvas on the main thread.

export * from './api.js';
export * from './charts.js';
export * from './types.js';

/** Load the WebAssembly: fetched beside this file, or from `input` (a URL, a Response, its bytes
 * or a compiled module). Calling it again does nothing. */
export default function init(input?: URL | string | Response | BufferSource | WebAssembly.Module): Promise<void>;
