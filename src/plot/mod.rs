//! Charts drawn with plotters on any backend: a canvas in the page, SVG in tests and exports.
//!
//! A [`LineChart`] is a description (title, axes, series, markers); [`LineChart::draw`] renders
//! it and returns a [`ChartView`] that maps pixels back to data for hover read-outs. Long series
//! are reduced to a min/max pair per pixel column before drawing (for display only).

//!
//! This file holds what both kinds of chart share (the pixel/data mapping, the palette,
//! decimation, ranges, ticks, SVG output); `line_chart.rs` and `heat_map.rs` draw.

mod heat_map;
#[cfg(test)]
mod layout_tests;
mod line_chart;

pub use heat_map::HeatMap;
pub use line_chart::{LegendPlace, LineChart, Marker, Series};

use plotters::coord::Shift;
use plotters::prelude::*;

/// A chart that could not be drawn (the backend refused: a canvas gone, a closed writer).
#[derive(Clone, Debug, PartialEq)]
pub struct DrawError(pub String);

impl std::fmt::Display for DrawError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The mapping between pixels and data of a drawn chart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChartView {
    pub plot_left_px: f64,
    pub plot_top_px: f64,
    pub plot_width_px: f64,
    pub plot_height_px: f64,
    pub x_min: f64,
    pub x_max: f64,
    pub y_min: f64,
    pub y_max: f64,
    pub y_reversed: bool,
}

impl ChartView {
    /// The mapping of a plot area drawn over the given pixel ranges and data ranges.
    pub(crate) fn new(
        (px, py): (std::ops::Range<i32>, std::ops::Range<i32>),
        (x_min, x_max): (f64, f64),
        (y_min, y_max): (f64, f64),
        y_reversed: bool,
    ) -> ChartView {
        ChartView {
            plot_left_px: px.start as f64,
            plot_top_px: py.start as f64,
            plot_width_px: (px.end - px.start) as f64,
            plot_height_px: (py.end - py.start) as f64,
            x_min,
            x_max,
            y_min,
            y_max,
            y_reversed,
        }
    }

    /// Data coordinates under a pixel, or None outside the plot area.
    pub fn to_data(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        let fx = (px - self.plot_left_px) / self.plot_width_px;
        let fy = (py - self.plot_top_px) / self.plot_height_px;
        if !(0.0..=1.0).contains(&fx) || !(0.0..=1.0).contains(&fy) {
            return None;
        }
        let x = self.x_min + fx * (self.x_max - self.x_min);
        let y = if self.y_reversed {
            self.y_min + fy * (self.y_max - self.y_min)
        } else {
            self.y_max - fy * (self.y_max - self.y_min)
        };
        Some((x, y))
    }
}

/// The palette the page uses: with oscillators, without, and others.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
];

pub fn parse_color(hex: &str) -> Option<RGBColor> {
    let h = hex.trim_start_matches('#');
    if h.len() != 6 {
        return None;
    }
    let v = u32::from_str_radix(h, 16).ok()?;
    Some(RGBColor((v >> 16) as u8, (v >> 8) as u8, v as u8))
}

/// Reduce a series to at most two points per pixel column (min and max, in order), keeping
/// the first and last points. Input x must be non-decreasing for the reduction to apply.
pub fn decimate(x: &[f64], y: &[f64], columns: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n <= 2 * columns.max(1) || !x.windows(2).all(|w| w[0] <= w[1]) {
        return (x[..n].to_vec(), y[..n].to_vec());
    }
    let (x0, x1) = (x[0], x[n - 1]);
    let width = (x1 - x0) / columns as f64;
    let mut ox = Vec::with_capacity(2 * columns + 2);
    let mut oy = Vec::with_capacity(2 * columns + 2);
    let mut i = 0;
    while i < n {
        let col = if width > 0.0 {
            (((x[i] - x0) / width) as usize).min(columns - 1)
        } else {
            0
        };
        let mut j = i;
        let (mut kmin, mut kmax) = (i, i);
        while j < n {
            let c = if width > 0.0 {
                (((x[j] - x0) / width) as usize).min(columns - 1)
            } else {
                0
            };
            if c != col {
                break;
            }
            if y[j] < y[kmin] {
                kmin = j;
            }
            if y[j] > y[kmax] {
                kmax = j;
            }
            j += 1;
        }
        let (a, b) = if kmin <= kmax {
            (kmin, kmax)
        } else {
            (kmax, kmin)
        };
        ox.push(x[a]);
        oy.push(y[a]);
        if b != a {
            ox.push(x[b]);
            oy.push(y[b]);
        }
        i = j;
    }
    if ox.last() != Some(&x[n - 1]) {
        ox.push(x[n - 1]);
        oy.push(y[n - 1]);
    }
    (ox, oy)
}

pub(crate) fn finite_range<'a>(values: impl Iterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for &v in values {
        if v.is_finite() {
            r = Some(match r {
                None => (v, v),
                Some((a, b)) => (a.min(v), b.max(v)),
            });
        }
    }
    r
}

/// Pad a range by a fraction of its span, and give a flat range some height.
pub(crate) fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 * (lo.abs() + hi.abs()).max(1e-300) {
        let d = if lo.abs() > 0.0 { 0.05 * lo.abs() } else { 1.0 };
        (lo - d, hi + d)
    } else {
        (lo - frac * span, hi + frac * span)
    }
}

/// Render a chart into an SVG document of the given size.
pub(crate) fn svg_document(
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<ChartView, DrawError>,
) -> Result<String, DrawError> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        draw(&root)?;
    }
    Ok(out)
}

/// A conservative width of a line of sans-serif text (a little wider than the average glyph),
/// so that layouts measured with it leave room on any backend.
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    0.56 * size * text.chars().count() as f64
}

/// The width of a line of text: the backend's measurement (the browser's, on a canvas) or the
/// conservative estimate, whichever is wider.
pub(crate) fn measure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
) -> f64 {
    let font = TextStyle::from(("sans-serif", size).into_font());
    let backend = root
        .estimate_text_size(text, &font)
        .map(|(w, _)| w as f64)
        .unwrap_or(0.0);
    backend.max(text_width(text, size))
}

/// A title that fits a width: the largest size from `max` down to `min` that fits on one line,
/// else two (or more) lines broken at spaces at the size that fits; never cut.
pub(crate) fn fit_title(
    title: &str,
    avail: f64,
    max: f64,
    min: f64,
    width: &dyn Fn(&str, f64) -> f64,
) -> (f64, Vec<String>) {
    if title.trim().is_empty() {
        return (max, Vec::new());
    }
    let mut size = max;
    while size > min {
        if width(title, size) <= avail {
            return (size, vec![title.to_string()]);
        }
        size -= 0.5 * (max / 17.0).max(0.1);
    }
    // Wrap at spaces at the smallest size; shrink further if one word is still too wide.
    let mut size = min;
    loop {
        let mut lines: Vec<String> = Vec::new();
        for word in title.split_whitespace() {
            match lines.last_mut() {
                Some(line) if width(&format!("{line} {word}"), size) <= avail => {
                    line.push(' ');
                    line.push_str(word);
                }
                _ => lines.push(word.to_string()),
            }
        }
        if lines.iter().all(|l| width(l, size) <= avail) || size <= 4.0 {
            return (size, lines);
        }
        size *= 0.9;
    }
}

/// Draw title lines centred at the top of an area, from pixel row `top`.
pub(crate) fn draw_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[String],
    size: f64,
    top: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let (w, _) = root.dim_in_pixel();
    for (k, line) in lines.iter().enumerate() {
        root.draw(&Text::new(
            line.clone(),
            ((w / 2) as i32, (top + k as f64 * size * 1.2).round() as i32),
            ("sans-serif", size)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
    }
    Ok(())
}

/// Tick positions for a count axis: whole numbers only, at a step of 1, 2, 5, 10… so that at
/// most `max_labels` fit.
pub(crate) fn integer_ticks((lo, hi): (f64, f64), max_labels: usize) -> Vec<f64> {
    let (a, b) = (lo.ceil(), hi.floor());
    if !(a.is_finite() && b.is_finite()) || b < a {
        return Vec::new();
    }
    let span = b - a;
    let mut step = 1.0;
    'outer: loop {
        for m in [1.0, 2.0, 5.0] {
            if span / (m * step) + 1.0 <= max_labels.max(1) as f64 {
                step *= m;
                break 'outer;
            }
        }
        step *= 10.0;
    }
    let first = (a / step).ceil() * step;
    let mut out = Vec::new();
    let mut v = first;
    while v <= b + 1e-9 {
        out.push(v);
        v += step;
    }
    out
}

/// Does the segment p–q cross the rectangle [x0, x1] × [y0, y1] (pixels)? Liang–Barsky.
pub(crate) fn segment_hits_rect(p: (f64, f64), q: (f64, f64), r: (f64, f64, f64, f64)) -> bool {
    let (x0, y0, x1, y1) = r;
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (pk, qk) in [
        (-dx, p.0 - x0),
        (dx, x1 - p.0),
        (-dy, p.1 - y0),
        (dy, y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return false;
            }
        } else {
            let t = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// The part of a series inside an x window, cut at the window's edges by linear interpolation
/// (x non-decreasing); series with x out of order keep the points inside the window.
pub(crate) fn window(x: &[f64], y: &[f64], (a, b): (f64, f64)) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if !x[..n].windows(2).all(|w| w[0] <= w[1]) {
        return x[..n]
            .iter()
            .zip(&y[..n])
            .filter(|(v, _)| (a..=b).contains(*v))
            .map(|(v, w)| (*v, *w))
            .unzip();
    }
    let lo = x[..n].partition_point(|v| *v < a);
    let hi = x[..n].partition_point(|v| *v <= b);
    let lerp = |i: usize, at: f64| {
        let t = (at - x[i - 1]) / (x[i] - x[i - 1]);
        y[i - 1] + t * (y[i] - y[i - 1])
    };
    let (mut ox, mut oy) = (Vec::new(), Vec::new());
    if lo > 0 && lo < n && x[lo] > a {
        ox.push(a);
        oy.push(lerp(lo, a));
    }
    ox.extend_from_slice(&x[lo..hi]);
    oy.extend_from_slice(&y[lo..hi]);
    if hi > 0 && hi < n && x[hi - 1] < b {
        ox.push(b);
        oy.push(lerp(hi, b));
    }
    (ox, oy)
}

/// Compact tick labels: 1.2e5 reads worse than 120000 on a hook-load axis, so keep plain
/// numbers up to a million and trim trailing zeros.
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    // Round-off around zero (−1.4e-17) is zero on an axis.
    if a < 1e-12 {
        return "0".into();
    }
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.4}")
    };
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::heat_map::edges;
    use super::*;

    #[test]
    fn decimation_keeps_extremes_and_bounds_points() {
        let x: Vec<f64> = (0..75_000).map(|i| i as f64 * 4e-4).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * 5.0 * t).sin())
            .collect();
        let (dx, dy) = decimate(&x, &y, 600);
        assert!(dx.len() <= 2 * 600 + 2, "{} points", dx.len());
        let max = dy.iter().cloned().fold(f64::MIN, f64::max);
        let min = dy.iter().cloned().fold(f64::MAX, f64::min);
        assert!(max > 0.999 && min < -0.999);
        assert_eq!(dx[0], 0.0);
        assert_eq!(*dx.last().unwrap(), *x.last().unwrap());
    }

    #[test]
    fn svg_has_title_labels_and_series() {
        let mut c = LineChart::new("Hook load", "time (s)", "hook load (kN)");
        c.add_series(
            "with oscillators",
            vec![0.0, 1.0, 2.0],
            vec![10.0, 20.0, 15.0],
            PALETTE[0],
            false,
        );
        c.add_series(
            "without",
            vec![0.0, 1.0, 2.0],
            vec![5.0, 6.0, 7.0],
            PALETTE[1],
            true,
        );
        let svg = c.to_svg(640, 360).unwrap();
        assert!(svg.contains("Hook load"));
        assert!(svg.contains("time (s)"));
        assert!(svg.contains("with oscillators"));
        assert!(svg.contains("<polyline") || svg.contains("<path"));
    }

    #[test]
    fn heat_map_draws_a_cell_per_point_in_ramp_colours() {
        let h = HeatMap {
            title: "Friction reduction".into(),
            x_label: "amplitude (kN)".into(),
            y_label: "tools".into(),
            z_label: "reduction".into(),
            xs: vec![10.0, 20.0, 30.0],
            ys: vec![1.0, 2.0],
            z: vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.9],
            ..Default::default()
        };
        let svg = h.to_svg(640, 400).unwrap();
        assert!(svg.contains("Friction reduction"));
        // The lowest and highest cells take the ramp's ends.
        assert!(svg.contains("#440154"), "lowest cell colour missing");
        assert!(
            svg.contains("#FDE725") || svg.contains("#fde725"),
            "highest cell colour missing"
        );
        assert_eq!(edges(&[10.0, 20.0, 30.0]), vec![5.0, 15.0, 25.0, 35.0]);
    }

    #[test]
    fn view_maps_pixels_back_to_data() {
        let mut c = LineChart::new("t", "x", "y");
        c.add_series("", vec![0.0, 10.0], vec![0.0, 100.0], PALETTE[0], false);
        let mut s = String::new();
        let view = {
            let root = SVGBackend::with_string(&mut s, (500, 300)).into_drawing_area();
            c.draw(&root).unwrap()
        };
        let (x, y) = view
            .to_data(
                view.plot_left_px + view.plot_width_px / 2.0,
                view.plot_top_px + view.plot_height_px,
            )
            .unwrap();
        assert!((x - 0.5 * (view.x_min + view.x_max)).abs() < 1e-9);
        assert!((y - view.y_min).abs() < 1e-9);
        assert!(view.to_data(0.0, 0.0).is_none());
    }
}
