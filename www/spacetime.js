// @ts-check
// Where the string sticks: the run's space-time map (MD down the side, time across), each cell
// coloured by the state most of its nodes were in (stuck, sliding down, sliding up) or by their
// mean velocity, for the case and its twin without oscillators side by side, with the tools and
// the kick-off point marked. Drawn straight into the canvas's pixels (a cell is a rectangle of
// one colour; no chart library needed), with a hover and keyboard read-out.
import { pixelRatio } from './charts.js';
import { formatReadout, toDisplay, unitLabel } from './units.js';

/** Colours of the three states: the one place they are set (the maps, the animation, and the
 * legends' swatches through the CSS variables --state-stuck, --state-down and --state-up). */
export const STATE_COLOURS = Object.freeze({ '-1': '#e07b1a', 0: '#9aa3ad', 1: '#1f6fb4' });
export const STATE_WORDS = Object.freeze({ '-1': 'sliding up', 0: 'stuck', 1: 'sliding down' });
const rgbOf = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
const STATE_RGB = Object.fromEntries(Object.entries(STATE_COLOURS).map(([k, hex]) => [k, rgbOf(hex)]));
for (const [name, s] of [
  ['stuck', 0],
  ['down', 1],
  ['up', -1],
]) {
  globalThis.document?.documentElement.style.setProperty(`--state-${name}`, STATE_COLOURS[s]);
}

/** An opaque RGB colour as one pixel of an ImageData seen as 32-bit words (RGBA bytes in memory
 * order, little-endian words). */
const LITTLE_ENDIAN = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;
// Rounded and clamped as ImageData's own bytes would take the values.
const clamped = new Uint8ClampedArray(3);
function packRgb(rgb) {
  clamped.set(rgb);
  const [R, G, B] = clamped;
  return (LITTLE_ENDIAN ? (255 << 24) | (B << 16) | (G << 8) | R : (R << 24) | (G << 16) | (B << 8) | 255) >>> 0;
}

/** RGB of a velocity on a diverging ramp: blue down, orange up, white at rest. */
function velocityRgb(v, scale) {
  const t = Math.max(-1, Math.min(1, v / scale));
  const [r, g, b] = t >= 0 ? STATE_RGB[1] : STATE_RGB[-1];
  const a = Math.abs(t);
  return [255 + (r - 255) * a, 255 + (g - 255) * a, 255 + (b - 255) * a];
}

/**
 * Draw the maps of `runs` (each `{label, map}`, map as `Run.result().space_time`) side by side.
 * Returns the layout for read-outs.
 * @param {HTMLCanvasElement} canvas
 * @param {{label: string, map: {md_m: Float64Array, time_s: Float64Array, state: Int8Array, velocity_m_s: Float64Array}}[]} runs
 * @param {{colour: 'state' | 'velocity', system: string, tools: {md_m: number, name: string}[], kopMdM: number | null, tdMdM: number}} o
 */
export function drawSpaceTime(canvas, runs, o) {
  const ratio = pixelRatio();
  const cssWidth = canvas.clientWidth || 640;
  const cssHeight = canvas.clientHeight || 360;
  canvas.width = Math.round(cssWidth * ratio);
  canvas.height = Math.round(cssHeight * ratio);
  const g = /** @type {CanvasRenderingContext2D} */ (canvas.getContext('2d'));
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  g.fillStyle = '#fff';
  g.fillRect(0, 0, cssWidth, cssHeight);
  const left = 64;
  const top = 22;
  const bottom = 30;
  const gap = 14;
  const panelWidth = (cssWidth - left - 8 - gap * (runs.length - 1)) / runs.length;
  const plotHeight = cssHeight - top - bottom;
  const depthUnit = unitLabel('depth', o.system);
  let vScale = 0;
  for (const r of runs) {
    const v = r.map.velocity_m_s;
    for (let i = 0, n = v.length; i < n; i++) vScale = Math.max(vScale, Math.abs(v[i]));
  }
  vScale = vScale || 1;
  const panels = [];
  runs.forEach((r, k) => {
    const m = r.map;
    const bins = m.md_m.length;
    const samples = m.time_s.length;
    const x0 = left + k * (panelWidth + gap);
    panels.push({ x0, width: panelWidth, run: r });
    if (!bins || !samples) return;
    // Cells into an image of samples × bins, scaled onto the panel: one 32-bit pixel a cell,
    // the state's colours packed once.
    const img = new ImageData(samples, bins);
    const pixels = new Uint32Array(img.data.buffer);
    const byVelocity = o.colour === 'velocity';
    const stateColour = [-1, 0, 1].map((k) => packRgb(STATE_RGB[k]));
    for (let s = 0; s < samples; s++) {
      for (let b = 0; b < bins; b++) {
        const i = s * bins + b;
        pixels[b * samples + s] = byVelocity
          ? packRgb(velocityRgb(m.velocity_m_s[i], vScale))
          : (stateColour[m.state[i] + 1] ?? stateColour[1]);
      }
    }
    const tile = document.createElement('canvas');
    tile.width = samples;
    tile.height = bins;
    /** @type {CanvasRenderingContext2D} */ (tile.getContext('2d')).putImageData(img, 0, 0);
    g.imageSmoothingEnabled = false;
    g.drawImage(tile, x0, top, panelWidth, plotHeight);
    g.fillStyle = '#222';
    g.font = '600 12px system-ui, sans-serif';
    g.textAlign = 'center';
    g.fillText(r.label, x0 + panelWidth / 2, top - 7);
    // Time axis: start and end.
    g.font = '11px system-ui, sans-serif';
    g.textAlign = 'left';
    g.fillText(`${formatReadout(m.time_s[0], 3)} s`, x0, top + plotHeight + 14);
    g.textAlign = 'right';
    g.fillText(`${formatReadout(m.time_s[samples - 1], 3)} s`, x0 + panelWidth, top + plotHeight + 14);
    g.textAlign = 'center';
    g.fillText('time', x0 + panelWidth / 2, top + plotHeight + 26);
  });
  // MD axis (shared): top, KOP and TD, and the tools.
  const md = runs[0]?.map.md_m;
  if (md?.length) {
    const mdTop = 0;
    const mdBottom = o.tdMdM;
    const yOf = (depth) => top + (plotHeight * (depth - mdTop)) / (mdBottom - mdTop);
    g.fillStyle = '#222';
    g.font = '11px system-ui, sans-serif';
    g.textAlign = 'right';
    const label = (depth, text) => g.fillText(text, left - 6, Math.min(top + plotHeight, Math.max(top + 9, yOf(depth) + 4)));
    label(0, `0 ${depthUnit}`);
    label(mdBottom, `${formatReadout(toDisplay('depth', o.system, mdBottom), 4)} ${depthUnit}`);
    g.save();
    g.translate(12, top + plotHeight / 2);
    g.rotate(-Math.PI / 2);
    g.textAlign = 'center';
    g.fillText(`MD (${depthUnit}), down`, 0, 0);
    g.restore();
    const mark = (depth, dashed, colour) => {
      g.strokeStyle = colour;
      g.lineWidth = 1;
      g.setLineDash(dashed ? [4, 3] : []);
      for (const p of panels) {
        g.beginPath();
        g.moveTo(p.x0, yOf(depth));
        g.lineTo(p.x0 + p.width, yOf(depth));
        g.stroke();
      }
      g.setLineDash([]);
    };
    if (o.kopMdM !== null && o.kopMdM > 0) {
      mark(o.kopMdM, true, '#444');
      label(o.kopMdM, 'KOP');
    }
    for (const t of o.tools) {
      mark(t.md_m, false, '#111');
      g.fillStyle = '#111';
      g.beginPath();
      g.moveTo(left - 4, yOf(t.md_m));
      g.lineTo(left, yOf(t.md_m) - 3);
      g.lineTo(left, yOf(t.md_m) + 3);
      g.fill();
    }
    return { panels, top, plotHeight, yOf, mdBottom, cssWidth, cssHeight };
  }
  return { panels, top, plotHeight, yOf: () => 0, mdBottom: 0, cssWidth, cssHeight };
}

/**
 * The cell under a point of the canvas (CSS pixels) in words, or '' outside the maps.
 * @param {ReturnType<typeof drawSpaceTime>} layout
 * @param {number} x
 * @param {number} y
 * @param {string} system
 */
export function spaceTimeReadout(layout, x, y, system) {
  const p = layout.panels.find((q) => x >= q.x0 && x < q.x0 + q.width);
  if (!p || y < layout.top || y >= layout.top + layout.plotHeight) return '';
  const m = p.run.map;
  const bins = m.md_m.length;
  const samples = m.time_s.length;
  if (!bins || !samples) return '';
  const s = Math.min(samples - 1, Math.floor(((x - p.x0) / p.width) * samples));
  const b = Math.min(bins - 1, Math.floor(((y - layout.top) / layout.plotHeight) * bins));
  const i = s * bins + b;
  const depth = `${formatReadout(toDisplay('depth', system, m.md_m[b]), 4)} ${unitLabel('depth', system)} MD`;
  const v = `${formatReadout(toDisplay('velocity', system, m.velocity_m_s[i]), 3)} ${unitLabel('velocity', system)}`;
  return `${p.run.label}: ${formatReadout(m.time_s[s], 4)} s, ${depth}: ${STATE_WORDS[m.state[i]] ?? 'stuck'} (mean velocity ${v})`;
}

/**
 * The share of cells in each state over the later half of a map's times (for the words under it).
 * @param {{time_s: Float64Array, state: Int8Array, md_m: Float64Array}} map
 */
export function stateShares(map) {
  const bins = map.md_m.length;
  const samples = map.time_s.length;
  const counts = { stuck: 0, down: 0, up: 0 };
  const from = Math.floor(samples / 2);
  for (let s = from; s < samples; s++) {
    for (let b = 0; b < bins; b++) {
      const x = map.state[s * bins + b];
      if (x === 1) counts.down++;
      else if (x === -1) counts.up++;
      else counts.stuck++;
    }
  }
  const n = counts.stuck + counts.down + counts.up || 1;
  return { stuck: counts.stuck / n, down: counts.down / n, up: counts.up / n };
}
