//! Line charts: series against a common x axis, with markers, a legend placed where the
//! curves are not, and the pixel/data mapping for hover read-outs.
//!
//! The layout is computed first ([`LineChart::layout`]): title (shrunk or wrapped to fit),
//! marker labels in a band above the plot (staggered in rows, thinned when they do not fit),
//! tick label counts that fit the axis, room on the right for the last x tick, and a legend in
//! a corner no curve crosses, or below the plot when every corner is taken.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    decimate, draw_title, finite_range, fit_title, integer_ticks, measure, padded,
    segment_hits_rect, svg_document, tick, window, ChartView, DrawError,
};

#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub color: RGBColor,
    pub dashed: bool,
    /// Drawn as dots, not joined (measured readings).
    pub points: bool,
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
    /// Device pixels per CSS pixel: fonts, line widths and margins grow by it (0 means 1).
    pub scale: f64,
    /// Show only this x range (a zoom); the y range follows the data inside it.
    pub x_window: Option<(f64, f64)>,
    /// The x axis counts things (tools): ticks at whole numbers only.
    pub x_integer: bool,
}

/// Where the legend goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LegendPlace {
    /// Inside the plot, top-left pixel of the box.
    Inside(f64, f64),
    /// In rows below the x axis, from this pixel row.
    Below(f64),
}

/// A marker label placed in the band above the plot.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedLabel {
    pub text: String,
    /// Pixel column of the marker line.
    pub line_px: f64,
    /// Left edge and top of the label.
    pub left: f64,
    pub top: f64,
    pub width: f64,
    /// Set on a label left of its line (near the right edge): drawn right-aligned at the line.
    pub right_aligned: bool,
}

/// Every position the chart's drawing uses, in pixels of the drawing area.
#[derive(Clone, Debug)]
pub struct Layout {
    pub scale: f64,
    pub title_size: f64,
    pub title_lines: Vec<String>,
    pub margin: f64,
    pub plot: (f64, f64, f64, f64), // left, top, right, bottom
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_labels: usize,
    pub y_labels: usize,
    pub y_area: f64,
    pub x_area: f64,
    pub labels: Vec<PlacedLabel>,
    pub label_size: f64,
    pub legend: Option<LegendPlace>,
    /// Legend box size (inside) or row height (below).
    pub legend_size: (f64, f64),
    pub legend_font: f64,
    /// Font sizes of the axis descriptions (shrunk to the axis length when long).
    pub x_desc_size: f64,
    pub y_desc_size: f64,
}

impl LineChart {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> LineChart {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            scale: 1.0,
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
            points: false,
        });
    }

    /// A series of dots (measured readings), not joined by lines.
    pub fn add_points(&mut self, name: &str, x: Vec<f64>, y: Vec<f64>, color: RGBColor) {
        self.series.push(Series {
            name: name.into(),
            x,
            y,
            color,
            dashed: false,
            points: true,
        });
    }

    fn s(&self) -> f64 {
        if self.scale.is_finite() && self.scale > 0.0 {
            self.scale
        } else {
            1.0
        }
    }

    /// The series as drawn: cut to the x window when there is one.
    fn visible(&self) -> Vec<(Vec<f64>, Vec<f64>)> {
        self.series
            .iter()
            .map(|s| match self.x_window {
                Some(w) if w.1 > w.0 => window(&s.x, &s.y, w),
                _ => {
                    let n = s.x.len().min(s.y.len());
                    (s.x[..n].to_vec(), s.y[..n].to_vec())
                }
            })
            .collect()
    }

    fn ranges(&self, visible: &[(Vec<f64>, Vec<f64>)]) -> ((f64, f64), (f64, f64)) {
        let xr = match self.x_window {
            Some(w) if w.1 > w.0 => w,
            _ => {
                let xr =
                    finite_range(visible.iter().flat_map(|s| s.0.iter())).unwrap_or((0.0, 1.0));
                let xr = if xr.1 > xr.0 { xr } else { padded(xr, 0.0) };
                if self.x_integer {
                    (xr.0 - 0.5, xr.1 + 0.5)
                } else {
                    xr
                }
            }
        };
        let yr = finite_range(visible.iter().flat_map(|s| s.1.iter())).unwrap_or((0.0, 1.0));
        (xr, padded(yr, 0.05))
    }

    fn named(&self) -> Vec<&Series> {
        if self.series.len() > 1 || self.series.iter().any(|s| !s.name.is_empty()) {
            self.series.iter().filter(|s| !s.name.is_empty()).collect()
        } else {
            Vec::new()
        }
    }

    /// Where everything goes on a `w` × `h` pixel area, with `width(text, size)` measuring text.
    pub fn layout(&self, w: f64, h: f64, width: &dyn Fn(&str, f64) -> f64) -> Layout {
        let visible = self.visible();
        self.layout_of(&visible, w, h, width)
    }

    fn layout_of(
        &self,
        visible: &[(Vec<f64>, Vec<f64>)],
        w: f64,
        h: f64,
        width: &dyn Fn(&str, f64) -> f64,
    ) -> Layout {
        let s = self.s();
        let margin = 10.0 * s;
        let (tick_font, desc_font, label_size, legend_font) =
            (12.0 * s, 13.0 * s, 11.0 * s, 12.0 * s);
        let (title_size, title_lines) =
            fit_title(&self.title, w - 2.0 * margin, 17.0 * s, 11.0 * s, width);
        let title_h = if title_lines.is_empty() {
            0.0
        } else {
            title_lines.len() as f64 * title_size * 1.2 + 4.0 * s
        };
        let ((mut x0, mut x1), (mut y0, mut y1)) = self.ranges(visible);
        // Tick label widths: the ends and the middle stand for all.
        let tick_w = |a: f64, b: f64| {
            [a, b, 0.5 * (a + b), a + 0.37 * (b - a)]
                .iter()
                .map(|v| width(&tick(*v), tick_font))
                .fold(0.0, f64::max)
        };
        let x_tick_w = tick_w(x0, x1);
        let y_tick_w = tick_w(y0, y1);
        let y_area = (y_tick_w + 12.0 * s + desc_font * 1.6).max(40.0 * s);
        let x_area = tick_font * 1.7 + desc_font * 1.6 + 4.0 * s;
        // The last x tick is centred on the right edge: half of it lies beyond the plot.
        let right_margin = margin.max(0.5 * x_tick_w + 4.0 * s);
        let left = margin + y_area;
        let right = (w - right_margin).max(left + 10.0);
        let plot_w = right - left;

        // Marker labels: above the plot in rows; a label that fits no row is left out.
        let max_rows = if w / s < 520.0 { 2 } else { 3 };
        let line_h = label_size * 1.3;
        let mut markers: Vec<&Marker> = self
            .markers
            .iter()
            .filter(|m| m.x.is_finite() && m.x >= x0 && m.x <= x1)
            .collect();
        markers.sort_by(|a, b| a.x.total_cmp(&b.x));
        let gap = 6.0 * s;
        // A label's connector runs from its row down to the plot: it must not cross a label in
        // a row nearer the plot (a higher row number), and a label must not cover the connector
        // of one farther out.
        let covers = |l: f64, lw: f64, x: f64| x >= l - 0.5 * gap && x <= l + lw + 0.5 * gap;
        type Placed = Vec<(String, f64, f64, usize, f64)>;
        let place = |texts: &[String]| -> (Placed, Vec<f64>) {
            let mut rows: Vec<f64> = Vec::new(); // right end of the last label in each row
            let mut placed: Placed = Vec::new();
            for (m, text) in markers.iter().zip(texts) {
                let px = left + (m.x - x0) / (x1 - x0) * plot_w;
                let lw = width(text, label_size);
                let mut l = px + 3.0 * s;
                if l + lw > w - margin * 0.5 {
                    l = px - 3.0 * s - lw;
                }
                let l = l.max(margin * 0.5);
                for r in 0..max_rows.min(rows.len() + 1) {
                    let free = rows.get(r).is_none_or(|end| l >= *end + gap);
                    let clear = placed.iter().all(|(_, ppx, pl, pr, plw)| {
                        (ppx - px).abs() < 2.0 * s
                            || !(*pr > r && covers(*pl, *plw, px) || *pr < r && covers(l, lw, *ppx))
                    });
                    if free && clear {
                        if r == rows.len() {
                            rows.push(l + lw);
                        } else {
                            rows[r] = l + lw;
                        }
                        placed.push((text.clone(), px, l, r, lw));
                        break;
                    }
                }
            }
            (placed, rows)
        };
        // Full names; else the first in full and the others by their last word ("Oscillator 1",
        // "2", "3"); else all by their last word; else as many as fit.
        let short = |m: &Marker| {
            m.label
                .trim()
                .rsplit_once(' ')
                .map_or(m.label.clone(), |(_, last)| last.to_string())
        };
        let full: Vec<String> = markers.iter().map(|m| m.label.clone()).collect();
        let mixed: Vec<String> = markers
            .iter()
            .enumerate()
            .map(|(k, m)| if k == 0 { m.label.clone() } else { short(m) })
            .collect();
        let shortest: Vec<String> = markers.iter().map(|m| short(m)).collect();
        let mut best = place(&full);
        for texts in [mixed, shortest] {
            if best.0.len() == markers.len() {
                break;
            }
            let next = place(&texts);
            if next.0.len() > best.0.len() {
                best = next;
            }
        }
        let (placed, rows) = best;
        let band_h = if rows.is_empty() {
            0.0
        } else {
            rows.len() as f64 * line_h + 3.0 * s
        };
        let top = margin + title_h + band_h;
        let band_top = margin + title_h;
        let labels = placed
            .into_iter()
            .map(|(text, line_px, l, r, lw)| PlacedLabel {
                text,
                line_px,
                left: l,
                // Row 0 is the top one; the rows below sit nearer the plot.
                top: band_top + r as f64 * line_h,
                width: lw,
                right_aligned: l + lw <= line_px,
            })
            .collect();

        // Legend: a corner box that no curve crosses, else rows below the axis.
        let named = self.named();
        let pad = 6.0 * s;
        let swatch = 20.0 * s;
        let legend_line = legend_font * 1.45;
        let text_w = named
            .iter()
            .map(|s| width(&s.name, legend_font))
            .fold(0.0, f64::max);
        let box_w = pad + swatch + pad + text_w + pad;
        let box_h = named.len() as f64 * legend_line + pad;
        let mut bottom = h - margin - x_area;
        let equalise = |x0: &mut f64, x1: &mut f64, y0: &mut f64, y1: &mut f64, bottom: f64| {
            if self.equal_aspect {
                let plot_h = (bottom - top).max(10.0);
                // Grow the shorter span away from the start (the rig at departure 0, TVD 0),
                // so the picture never shows a negative depth above the surface.
                let per_px = ((*x1 - *x0) / plot_w).max((*y1 - *y0) / plot_h);
                *x1 = *x0 + per_px * plot_w;
                *y1 = *y0 + per_px * plot_h;
            }
        };
        equalise(&mut x0, &mut x1, &mut y0, &mut y1, bottom);
        let mut legend = None;
        let mut legend_size = (box_w, box_h);
        if !named.is_empty() {
            let inset = 6.0 * s;
            let fits = box_w + 2.0 * inset <= plot_w && box_h + 2.0 * inset <= bottom - top;
            let corners = [
                (right - inset - box_w, top + inset),
                (left + inset, top + inset),
                (right - inset - box_w, bottom - inset - box_h),
                (left + inset, bottom - inset - box_h),
            ];
            let to_px = |x: f64, y: f64| {
                let fy = (y - y0) / (y1 - y0);
                let fy = if self.y_reversed { 1.0 - fy } else { fy };
                (
                    left + (x - x0) / (x1 - x0) * plot_w,
                    bottom - fy * (bottom - top),
                )
            };
            let columns = plot_w.max(1.0) as usize;
            let paths: Vec<Vec<(f64, f64)>> = visible
                .iter()
                .map(|(x, y)| {
                    let (dx, dy) = decimate(x, y, columns);
                    dx.into_iter()
                        .zip(dy)
                        .filter(|(a, b)| a.is_finite() && b.is_finite())
                        .map(|(a, b)| to_px(a, b))
                        .collect()
                })
                .collect();
            let crossed = |(cx, cy): (f64, f64)| {
                let r = (
                    cx - 3.0 * s,
                    cy - 3.0 * s,
                    cx + box_w + 3.0 * s,
                    cy + box_h + 3.0 * s,
                );
                paths.iter().any(|p| match p.len() {
                    0 => false,
                    1 => segment_hits_rect(p[0], p[0], r),
                    _ => p.windows(2).any(|q| segment_hits_rect(q[0], q[1], r)),
                })
            };
            legend = if fits {
                corners
                    .iter()
                    .find(|c| !crossed(**c))
                    .map(|&(cx, cy)| LegendPlace::Inside(cx, cy))
            } else {
                None
            };
            if legend.is_none() {
                // Rows below the x axis label, entries side by side.
                let mut rows_n = 1;
                let mut x = left;
                for s_ in &named {
                    let ew = swatch + pad + width(&s_.name, legend_font) + 2.0 * pad;
                    if x + ew > w - margin && x > left {
                        rows_n += 1;
                        x = left;
                    }
                    x += ew;
                }
                let legend_h = rows_n as f64 * legend_line + 2.0 * s;
                bottom -= legend_h;
                legend = Some(LegendPlace::Below(h - margin - legend_h + 2.0 * s));
                legend_size = (w - margin - left, legend_line);
                let ((a, b), (c, d)) = self.ranges(visible);
                (x0, x1, y0, y1) = (a, b, c, d);
                equalise(&mut x0, &mut x1, &mut y0, &mut y1, bottom);
            }
        }
        let plot_h = (bottom - top).max(10.0);
        let x_labels = ((plot_w / (x_tick_w + 18.0 * s)).floor() as usize).clamp(2, 10);
        let y_labels = ((plot_h / (tick_font * 2.6)).floor() as usize).clamp(2, 10);
        let shrink = |text: &str, avail: f64| {
            let mut size = desc_font;
            while size > 8.0 * s && width(text, size) > avail {
                size -= 0.5 * s;
            }
            size
        };
        let x_desc_size = shrink(&self.x_label, plot_w);
        let y_desc_size = shrink(&self.y_label, plot_h);
        Layout {
            x_desc_size,
            y_desc_size,
            scale: s,
            title_size,
            title_lines,
            margin,
            plot: (left, top, right, bottom),
            x_range: (x0, x1),
            y_range: (y0, y1),
            x_labels,
            y_labels,
            y_area,
            x_area,
            labels,
            label_size,
            legend,
            legend_size,
            legend_font,
        }
    }

    /// Draw on a plotters drawing area; returns the pixel/data mapping.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<ChartView, DrawError> {
        let err =
            |e: DrawingAreaErrorKind<DB::ErrorType>| DrawError(format!("drawing failed: {e:?}"));
        root.fill(&WHITE).map_err(err)?;
        let (w, h) = root.dim_in_pixel();
        let visible = self.visible();
        let lay = self.layout_of(&visible, w as f64, h as f64, &|t, size| {
            measure(root, t, size)
        });
        let s = lay.scale;
        let px = |v: f64| v.round() as i32;
        let (_, top, right, bottom) = lay.plot;
        let ((x0, x1), (y0, y1)) = (lay.x_range, lay.y_range);
        draw_title(root, &lay.title_lines, lay.title_size, lay.margin).map_err(err)?;
        let y_axis = if self.y_reversed { y1..y0 } else { y0..y1 };
        let mut chart = ChartBuilder::on(root)
            .margin_top(px(top))
            .margin_left(px(lay.margin))
            .margin_right(px(w as f64 - right))
            .margin_bottom(px(h as f64 - bottom - lay.x_area))
            .x_label_area_size(px(lay.x_area))
            .y_label_area_size(px(lay.y_area))
            .build_cartesian_2d(x0..x1, y_axis)
            .map_err(err)?;
        let int_ticks = if self.x_integer {
            integer_ticks((x0, x1), lay.x_labels)
        } else {
            Vec::new()
        };
        let x_fmt = |v: &f64| {
            if self.x_integer {
                if int_ticks.iter().any(|t| (t - v).abs() < 1e-6) {
                    tick(*v)
                } else {
                    String::new()
                }
            } else {
                tick(*v)
            }
        };
        // On a count axis, ask for one label per whole number (blank where it is not a tick).
        let x_labels = if self.x_integer {
            ((x1 - x0).ceil() as usize + 1).min(40)
        } else {
            lay.x_labels
        };
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_labels(x_labels)
            .y_labels(lay.y_labels)
            .label_style(("sans-serif", 12.0 * s))
            .axis_desc_style(("sans-serif", lay.x_desc_size.min(lay.y_desc_size)))
            .set_all_tick_mark_size(px(4.0 * s))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215).stroke_width(px(s).max(1) as u32))
            .axis_style(RGBColor(60, 60, 60).stroke_width(px(s).max(1) as u32))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&|v| tick(*v))
            .draw()
            .map_err(err)?;
        let (px_range, py_range) = chart.plotting_area().get_pixel_range();
        let columns = ((px_range.end - px_range.start).max(1)) as usize;
        let thin = px(s).max(1) as u32;
        let grey = RGBColor(150, 150, 150);
        for m in &self.markers {
            if !(x0..=x1).contains(&m.x) {
                continue;
            }
            chart
                .draw_series(LineSeries::new(
                    vec![(m.x, y0), (m.x, y1)],
                    ShapeStyle::from(grey).stroke_width(thin),
                ))
                .map_err(err)?;
        }
        for l in &lay.labels {
            let x = px(l.line_px);
            root.draw(&PathElement::new(
                vec![(x, px(l.top + 0.5 * lay.label_size)), (x, px(top))],
                ShapeStyle::from(RGBColor(190, 190, 190)).stroke_width(thin),
            ))
            .map_err(err)?;
            // Measured text can be narrower than the room kept for it: a label left of its line
            // is anchored at its right end so that it stays next to the line.
            let (x, h) = if l.right_aligned {
                (l.left + l.width, HPos::Right)
            } else {
                (l.left, HPos::Left)
            };
            root.draw(&Text::new(
                l.text.clone(),
                (px(x), px(l.top)),
                ("sans-serif", lay.label_size)
                    .into_font()
                    .color(&RGBColor(70, 70, 70))
                    .pos(Pos::new(h, VPos::Top)),
            ))
            .map_err(err)?;
        }
        let (wide, narrow) = (px(2.0 * s).max(1) as u32, thin);
        for (series, (x, y)) in self.series.iter().zip(&visible) {
            if series.points {
                let radius = px(3.0 * s).max(2);
                let dots = x
                    .iter()
                    .zip(y.iter())
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .map(|(&a, &b)| Circle::new((a, b), radius, series.color.filled()));
                chart.draw_series(dots).map_err(err)?;
                continue;
            }
            let (dx, dy) = decimate(x, y, columns);
            let pts: Vec<(f64, f64)> = dx
                .into_iter()
                .zip(dy)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
            let style = ShapeStyle::from(series.color).stroke_width(if series.dashed {
                narrow
            } else {
                wide
            });
            if series.dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts, px(6.0 * s), px(4.0 * s), style))
                    .map_err(err)?;
            } else {
                chart
                    .draw_series(LineSeries::new(pts, style))
                    .map_err(err)?;
            }
        }
        self.draw_legend(root, &lay, w as f64).map_err(err)?;
        root.present().map_err(err)?;
        Ok(ChartView::new(
            (px_range, py_range),
            (x0, x1),
            (y0, y1),
            self.y_reversed,
        ))
    }

    fn draw_legend<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        lay: &Layout,
        w: f64,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let Some(place) = lay.legend else {
            return Ok(());
        };
        let s = lay.scale;
        let px = |v: f64| v.round() as i32;
        let (pad, swatch, line) = (6.0 * s, 20.0 * s, lay.legend_font * 1.45);
        let font = ("sans-serif", lay.legend_font).into_font();
        let entry =
            |x: f64, yc: f64, series: &Series| -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
                let style = ShapeStyle::from(series.color).stroke_width(px(2.0 * s).max(1) as u32);
                if series.points {
                    root.draw(&Circle::new(
                        (px(x + 0.5 * swatch), px(yc)),
                        px(3.0 * s).max(2),
                        series.color.filled(),
                    ))?;
                } else if series.dashed {
                    for (a, b) in [(0.0, 0.4), (0.6, 1.0)] {
                        root.draw(&PathElement::new(
                            vec![(px(x + a * swatch), px(yc)), (px(x + b * swatch), px(yc))],
                            style,
                        ))?;
                    }
                } else {
                    root.draw(&PathElement::new(
                        vec![(px(x), px(yc)), (px(x + swatch), px(yc))],
                        style,
                    ))?;
                }
                root.draw(&Text::new(
                    series.name.clone(),
                    (px(x + swatch + pad), px(yc)),
                    font.color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center)),
                ))
            };
        let named = self.named();
        match place {
            LegendPlace::Inside(x, y) => {
                let (bw, bh) = lay.legend_size;
                root.draw(&Rectangle::new(
                    [(px(x), px(y)), (px(x + bw), px(y + bh))],
                    WHITE.mix(0.9).filled(),
                ))?;
                root.draw(&Rectangle::new(
                    [(px(x), px(y)), (px(x + bw), px(y + bh))],
                    RGBColor(200, 200, 200).stroke_width(px(s).max(1) as u32),
                ))?;
                for (k, series) in named.iter().enumerate() {
                    entry(x + pad, y + 0.5 * pad + (k as f64 + 0.5) * line, series)?;
                }
            }
            LegendPlace::Below(y) => {
                let left = lay.plot.0;
                let (mut x, mut row) = (left, 0.0);
                for series in named {
                    let ew =
                        swatch + pad + measure(root, &series.name, lay.legend_font) + 2.0 * pad;
                    if x + ew > w - lay.margin && x > left {
                        row += 1.0;
                        x = left;
                    }
                    entry(x, y + (row + 0.5) * line, series)?;
                    x += ew;
                }
            }
        }
        Ok(())
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, DrawError> {
        svg_document(width, height, |root| self.draw(root))
    }
}
