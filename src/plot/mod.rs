//! Charts drawn with plotters on any backend: a canvas in the page, SVG in tests and exports.
//!
//! A [`LineChart`] is a description (title, axes, series, markers); [`LineChart::draw`] renders
//! it and returns a [`ChartView`] that maps pixels back to data for hover read-outs. Long series
//! are reduced to a min/max pair per pixel column before drawing (for display only).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub color: RGBColor,
    pub dashed: bool,
}

#[derive(Clone, Debug)]
pub struct Marker {
    pub x: f64,
    pub label: String,
}

#[derive(Clone, Debug, Default)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Vertical lines with a label (oscillator positions, the snapshot time).
    pub markers: Vec<Marker>,
    /// Draw y growing downward (TVD in a vertical section).
    pub y_reversed: bool,
    /// Equal scales on both axes (a vertical section drawn to scale).
    pub equal_aspect: bool,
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
    fn new(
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

fn finite_range<'a>(values: impl Iterator<Item = &'a f64>) -> Option<(f64, f64)> {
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
fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 * (lo.abs() + hi.abs()).max(1e-300) {
        let d = if lo.abs() > 0.0 { 0.05 * lo.abs() } else { 1.0 };
        (lo - d, hi + d)
    } else {
        (lo - frac * span, hi + frac * span)
    }
}

impl LineChart {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> LineChart {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
        }
    }

    pub fn add_series(
        &mut self,
        name: &str,
        x: Vec<f64>,
        y: Vec<f64>,
        color: RGBColor,
        dashed: bool,
    ) {
        self.series.push(Series {
            name: name.into(),
            x,
            y,
            color,
            dashed,
        });
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let xr = finite_range(self.series.iter().flat_map(|s| s.x.iter())).unwrap_or((0.0, 1.0));
        let yr = finite_range(self.series.iter().flat_map(|s| s.y.iter())).unwrap_or((0.0, 1.0));
        let xr = if xr.1 > xr.0 { xr } else { padded(xr, 0.0) };
        (xr, padded(yr, 0.05))
    }

    /// Draw on a plotters drawing area; returns the pixel/data mapping.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<ChartView, String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("drawing failed: {e:?}");
        root.fill(&WHITE).map_err(err)?;
        let ((mut x0, mut x1), (mut y0, mut y1)) = self.ranges();
        let (w, h) = root.dim_in_pixel();
        if self.equal_aspect {
            // Grow the shorter span so one metre is the same length on both axes.
            let plot_w = (w as f64 - 90.0).max(10.0);
            let plot_h = (h as f64 - 80.0).max(10.0);
            let per_px = ((x1 - x0) / plot_w).max((y1 - y0) / plot_h);
            let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            x0 = cx - 0.5 * per_px * plot_w;
            x1 = cx + 0.5 * per_px * plot_w;
            y0 = cy - 0.5 * per_px * plot_h;
            y1 = cy + 0.5 * per_px * plot_h;
        }
        let y_axis = if self.y_reversed { y1..y0 } else { y0..y1 };
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 17))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y_axis)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .light_line_style(RGBColor(235, 235, 235))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(err)?;
        let (px_range, py_range) = chart.plotting_area().get_pixel_range();
        let columns = ((px_range.end - px_range.start).max(1)) as usize;
        for m in &self.markers {
            if !(x0..=x1).contains(&m.x) {
                continue;
            }
            let style = ShapeStyle::from(RGBColor(150, 150, 150)).stroke_width(1);
            chart
                .draw_series(LineSeries::new(vec![(m.x, y0), (m.x, y1)], style))
                .map_err(err)?;
            let top = if self.y_reversed { y0 } else { y1 };
            chart
                .draw_series(std::iter::once(Text::new(
                    m.label.clone(),
                    (m.x, top),
                    ("sans-serif", 11)
                        .into_font()
                        .color(&RGBColor(90, 90, 90))
                        .pos(Pos::new(HPos::Left, VPos::Top)),
                )))
                .map_err(err)?;
        }
        for s in &self.series {
            let (dx, dy) = decimate(&s.x, &s.y, columns);
            let pts: Vec<(f64, f64)> = dx
                .into_iter()
                .zip(dy)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
            let style = ShapeStyle::from(s.color).stroke_width(if s.dashed { 1 } else { 2 });
            let anno = if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts, 6, 4, style))
                    .map_err(err)?
            } else {
                chart
                    .draw_series(LineSeries::new(pts, style))
                    .map_err(err)?
            };
            let color = s.color;
            anno.label(s.name.clone()).legend(move |(x, y)| {
                PathElement::new(
                    vec![(x, y), (x + 18, y)],
                    ShapeStyle::from(color).stroke_width(2),
                )
            });
        }
        if self.series.len() > 1 || self.series.iter().any(|s| !s.name.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font(("sans-serif", 12))
                .position(self.emptiest_corner((x0, x1), (y0, y1)))
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)?;
        Ok(ChartView::new(
            (px_range, py_range),
            (x0, x1),
            (y0, y1),
            self.y_reversed,
        ))
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, String> {
        svg_document(width, height, |root| self.draw(root))
    }

    /// The plot corner with the fewest data points under it, for the legend, so that it does
    /// not hide the curves.
    fn emptiest_corner(&self, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
        // Corner boxes of 40 % × 35 % of the plot, counted in screen terms (top = high y,
        // or low y when the axis is reversed).
        let mut counts = [0usize; 4]; // upper-right, upper-left, lower-right, lower-left
        let (wx, wy) = (x1 - x0, y1 - y0);
        if wx <= 0.0 || wy <= 0.0 {
            return SeriesLabelPosition::UpperRight;
        }
        for s in &self.series {
            for (x, y) in s.x.iter().zip(&s.y) {
                let fx = (x - x0) / wx;
                let mut fy = (y - y0) / wy; // 0 at the bottom of the screen
                if self.y_reversed {
                    fy = 1.0 - fy;
                }
                let right = fx >= 0.6;
                let left = fx <= 0.4;
                let top = fy >= 0.65;
                let bottom = fy <= 0.35;
                if top && right {
                    counts[0] += 1;
                }
                if top && left {
                    counts[1] += 1;
                }
                if bottom && right {
                    counts[2] += 1;
                }
                if bottom && left {
                    counts[3] += 1;
                }
            }
        }
        match (0..4).min_by_key(|&k| (counts[k], k)).unwrap_or(0) {
            0 => SeriesLabelPosition::UpperRight,
            1 => SeriesLabelPosition::UpperLeft,
            2 => SeriesLabelPosition::LowerRight,
            _ => SeriesLabelPosition::LowerLeft,
        }
    }
}

/// Render a chart into an SVG document of the given size.
fn svg_document(
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<ChartView, String>,
) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        draw(&root)?;
    }
    Ok(out)
}

/// Compact tick labels: 1.2e5 reads worse than 120000 on a hook-load axis, so keep plain
/// numbers up to a million and trim trailing zeros.
fn tick(v: f64) -> String {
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

/// A two-parameter sweep drawn as coloured cells with a colour bar.
#[derive(Clone, Debug, Default)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub z_label: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// Row-major: z[iy * xs.len() + ix].
    pub z: Vec<f64>,
}

/// Cell edges around sorted centres: midpoints between neighbours, half a gap beyond the ends.
fn edges(c: &[f64]) -> Vec<f64> {
    match c.len() {
        0 => vec![0.0, 1.0],
        1 => vec![
            c[0] - 0.5 * c[0].abs().max(1.0),
            c[0] + 0.5 * c[0].abs().max(1.0),
        ],
        n => {
            let mut e = Vec::with_capacity(n + 1);
            e.push(c[0] - 0.5 * (c[1] - c[0]));
            for k in 1..n {
                e.push(0.5 * (c[k - 1] + c[k]));
            }
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

/// A perceptually ordered blue-to-yellow ramp (viridis end points and middle).
fn ramp(t: f64) -> RGBColor {
    let stops = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (stops.len() - 1) as f64;
    let k = (x.floor() as usize).min(stops.len() - 2);
    let f = x - k as f64;
    let (a, b) = (stops[k], stops[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl HeatMap {
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<ChartView, String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("drawing failed: {e:?}");
        root.fill(&WHITE).map_err(err)?;
        let (w, _) = root.dim_in_pixel();
        let (main, bar) = root.split_horizontally(w.saturating_sub(90).max(10));
        let xe = edges(&self.xs);
        let ye = edges(&self.ys);
        let (x0, x1) = (xe[0], xe[xe.len() - 1]);
        let (y0, y1) = (ye[0], ye[ye.len() - 1]);
        let (zmin, zmax) = finite_range(self.z.iter()).unwrap_or((0.0, 1.0));
        let span = if zmax > zmin { zmax - zmin } else { 1.0 };
        let mut chart = ChartBuilder::on(&main)
            .caption(&self.title, ("sans-serif", 17))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 12))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(err)?;
        let nx = self.xs.len();
        for (iy, _) in self.ys.iter().enumerate() {
            for ix in 0..nx {
                let Some(&z) = self.z.get(iy * nx + ix) else {
                    continue;
                };
                let color = if z.is_finite() {
                    ramp((z - zmin) / span)
                } else {
                    RGBColor(220, 220, 220)
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                        color.filled(),
                    )))
                    .map_err(err)?;
            }
        }
        let (px, py) = chart.plotting_area().get_pixel_range();
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(50)
            .margin_right(8)
            .y_label_area_size(52)
            .build_cartesian_2d(0.0..1.0, zmin..(zmin + span))
            .map_err(err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&self.z_label)
            .label_style(("sans-serif", 11))
            .y_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(err)?;
        let steps = 64;
        for k in 0..steps {
            let a = zmin + span * k as f64 / steps as f64;
            let b = zmin + span * (k + 1) as f64 / steps as f64;
            cb.draw_series(std::iter::once(Rectangle::new(
                [(0.0, a), (1.0, b)],
                ramp((k as f64 + 0.5) / steps as f64).filled(),
            )))
            .map_err(err)?;
        }
        root.present().map_err(err)?;
        Ok(ChartView::new((px, py), (x0, x1), (y0, y1), false))
    }

    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, String> {
        svg_document(width, height, |root| self.draw(root))
    }
}

#[cfg(test)]
mod tests {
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
    fn the_legend_goes_where_the_curves_are_not() {
        // A hook load rising to a plateau fills the upper right: the legend leaves it.
        let mut c = LineChart::new("t", "x", "y");
        let x: Vec<f64> = (0..100).map(|k| k as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 30.0 * (1.0 - (-v / 10.0).exp())).collect();
        c.add_series("a", x.clone(), y.clone(), PALETTE[0], false);
        let pos = c.emptiest_corner((0.0, 99.0), (0.0, 31.5));
        assert!(matches!(pos, SeriesLabelPosition::LowerRight), "{pos:?}");
        // A falling curve (friction dropping along the string) leaves the upper right free.
        let mut c = LineChart::new("t", "x", "y");
        c.add_series(
            "b",
            x.clone(),
            x.iter().map(|v| 30.0 * (-v / 10.0).exp()).collect(),
            PALETTE[0],
            false,
        );
        let pos = c.emptiest_corner((0.0, 99.0), (0.0, 31.5));
        assert!(matches!(pos, SeriesLabelPosition::UpperRight), "{pos:?}");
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
