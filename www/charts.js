// Chart drawing on the main thread (plotters needs window() to measure text). Each chart is a
// LineChart built from the results, drawn on its canvas at the canvas's CSS size, and keeps the
// ChartView it returns for hover read-outs.
import { LineChart } from './pkg/slidelab.js';

export const COLOR_WITH = '#0072b2';
export const COLOR_WITHOUT = '#d55e00';

/** Size the canvas's bitmap to its box on screen, so text is drawn at 1:1. */
export function fitCanvas(canvas) {
  const rect = canvas.getBoundingClientRect();
  const w = Math.max(200, Math.round(rect.width));
  const h = Math.max(150, Math.round(rect.height));
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
}

/** Scale a Float64Array into a new one (unit conversion at the edge). */
export function scaled(series, factor, offset = 0) {
  const out = new Float64Array(series.length);
  for (let i = 0; i < series.length; i++) out[i] = series[i] * factor + offset;
  return out;
}

/** Hook load against time, with and without oscillators. */
export function hookLoadChart(withRun, withoutRun) {
  const chart = new LineChart('Hook load', 'time (s)', 'hook load (kN)');
  if (withoutRun) chart.addSeries('without oscillators', withoutRun.time_s, scaled(withoutRun.hook_load_n, 1e-3), COLOR_WITHOUT, true);
  if (withRun) chart.addSeries('with oscillators', withRun.time_s, scaled(withRun.hook_load_n, 1e-3), COLOR_WITH, false);
  return chart;
}

/** Draw a LineChart on a canvas; returns the ChartView (free the chart description after). */
export function drawOn(canvas, chart) {
  fitCanvas(canvas);
  try {
    return chart.draw(canvas);
  } finally {
    chart.free();
  }
}
