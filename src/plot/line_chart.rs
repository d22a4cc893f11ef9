//! Line charts: series against a common x axis, with markers, a legend placed where the
//! curves are not, and the pixel/data mapping for hover read-outs.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{decimate, finite_range, padded, svg_document, tick, ChartView, DrawError};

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
    ) -> Result<ChartView, DrawError> {
        let err =
            |e: DrawingAreaErrorKind<DB::ErrorType>| DrawError(format!("drawing failed: {e:?}"));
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
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, DrawError> {
        svg_document(width, height, |root| self.draw(root))
    }

    /// The plot corner with the fewest data points under it, for the legend, so that it does
    /// not hide the curves.
    pub(crate) fn emptiest_corner(
        &self,
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
    ) -> SeriesLabelPosition {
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
