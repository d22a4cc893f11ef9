// The Node entry: the WebAssembly is loaded on import. No charts (LineChart, HeatMap): plotters
// measures chart text through a browser window.

export * from './api.js';
export * from './types.js';

/** The WebAssembly is loaded on import in Node: resolves at once (for code shared with browsers). */
export default function init(input?: unknown): Promise<void>;
