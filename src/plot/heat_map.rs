//! Heat maps: a two-parameter sweep as coloured cells with a colour bar.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    draw_title, finite_range, fit_title, integer_ticks, measure, svg_document, text_width, tick,
    ChartView, DrawError,
};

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
    /// Device pixels per CSS pixel (0 means 1).
    pub scale: f64,
    /// The axes count things (tools): ticks at whole numbers only.
    pub x_integer: bool,
    pub y_integer: bool,
}

/// Cell edges around sorted centres: midpoints between neighbours, half a gap beyond the ends.
pub(crate) fn edges(c: &[f64]) -> Vec<f64> {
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
    ) -> Result<ChartView, DrawError> {
        let err =
            |e: DrawingAreaErrorKind<DB::ErrorType>| DrawError(format!("drawing failed: {e:?}"));
        root.fill(&WHITE).map_err(err)?;
        let s = if self.scale.is_finite() && self.scale > 0.0 {
            self.scale
        } else {
            1.0
        };
        let px = |v: f64| v.round() as i32;
        let (w, h) = root.dim_in_pixel();
        let margin = 10.0 * s;
        let (title_size, lines) = fit_title(
            &self.title,
            w as f64 - 2.0 * margin,
            17.0 * s,
            11.0 * s,
            &|t, size| measure(root, t, size),
        );
        draw_title(root, &lines, title_size, margin).map_err(err)?;
        let title_h = lines.len() as f64 * title_size * 1.2 + 6.0 * s;
        let body = root.margin(px(margin + title_h), 0, 0, 0);
        let bar_w = 96.0 * s;
        let (main, bar) = body.split_horizontally(px((w as f64 - bar_w).max(10.0)));
        let xe = edges(&self.xs);
        let ye = edges(&self.ys);
        let (x0, x1) = (xe[0], xe[xe.len() - 1]);
        let (y0, y1) = (ye[0], ye[ye.len() - 1]);
        let (zmin, zmax) = finite_range(self.z.iter()).unwrap_or((0.0, 1.0));
        let span = if zmax > zmin { zmax - zmin } else { 1.0 };
        let tick_font = 12.0 * s;
        let widest = |a: f64, b: f64| {
            [a, b, 0.5 * (a + b)]
                .iter()
                .map(|v| text_width(&tick(*v), tick_font))
                .fold(0.0, f64::max)
        };
        let x_tick_w = widest(x0, x1);
        let y_area = (widest(y0, y1) + 12.0 * s + 13.0 * s * 1.6).max(40.0 * s);
        let x_area = tick_font * 1.7 + 13.0 * s * 1.6 + 4.0 * s;
        let plot_w = w as f64 - bar_w - margin - y_area - 0.5 * x_tick_w;
        let plot_h = h as f64 - margin - title_h - x_area - margin;
        let shrink = |text: &str, avail: f64| {
            let mut size = 13.0 * s;
            while size > 8.0 * s && measure(root, text, size) > avail {
                size -= 0.5 * s;
            }
            size
        };
        let desc_size = shrink(&self.x_label, plot_w).min(shrink(&self.y_label, plot_h));
        let x_n = ((plot_w / (x_tick_w + 18.0 * s)).floor() as usize).clamp(2, 10);
        let y_n = ((plot_h / (tick_font * 2.6)).floor() as usize).clamp(2, 10);
        let mut chart = ChartBuilder::on(&main)
            .margin_left(px(margin))
            .margin_right(px((0.5 * x_tick_w + 4.0 * s).max(margin)))
            .margin_bottom(px(margin))
            .x_label_area_size(px(x_area))
            .y_label_area_size(px(y_area))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        let xt = integer_ticks((x0, x1), x_n);
        let yt = integer_ticks((y0, y1), y_n);
        let fmt_on = |ints: &[f64], on: bool, v: f64| {
            if !on || ints.iter().any(|t| (t - v).abs() < 1e-6) {
                tick(v)
            } else {
                String::new()
            }
        };
        let x_fmt = |v: &f64| fmt_on(&xt, self.x_integer, *v);
        let y_fmt = |v: &f64| fmt_on(&yt, self.y_integer, *v);
        // A few cells: one tick at each swept value (the cell centres), not at round numbers
        // between them (a sweep over 1 and 3 tools has no cell at 0 or 4).
        let (centred_x, centred_y) = (self.xs.len() <= 12, self.ys.len() <= 12);
        let count = |on: bool, a: f64, b: f64, n: usize| {
            if on {
                ((b - a).ceil() as usize + 1).min(40)
            } else {
                n
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_labels(if centred_x {
                0
            } else {
                count(self.x_integer, x0, x1, x_n)
            })
            .y_labels(if centred_y {
                0
            } else {
                count(self.y_integer, y0, y1, y_n)
            })
            .label_style(("sans-serif", tick_font))
            .axis_desc_style(("sans-serif", desc_size))
            .set_all_tick_mark_size(px(4.0 * s))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .draw()
            .map_err(err)?;
        let font = ("sans-serif", tick_font).into_font().color(&BLACK);
        let mark = ShapeStyle::from(BLACK).stroke_width(px(s).max(1) as u32);
        if centred_x {
            let mut last_right = f64::MIN;
            for &c in &self.xs {
                let (bx, by) = chart.backend_coord(&(c, y0));
                let label = tick(c);
                let lw = text_width(&label, tick_font);
                root.draw(&PathElement::new(
                    vec![(bx, by), (bx, by + px(4.0 * s))],
                    mark,
                ))
                .map_err(err)?;
                if bx as f64 - 0.5 * lw < last_right + 6.0 * s {
                    continue; // thinned: it would touch the previous label
                }
                last_right = bx as f64 + 0.5 * lw;
                root.draw(&Text::new(
                    label,
                    (bx, by + px(6.0 * s)),
                    font.pos(Pos::new(HPos::Center, VPos::Top)),
                ))
                .map_err(err)?;
            }
        }
        if centred_y {
            let mut last_top = f64::MAX;
            for &c in &self.ys {
                let (bx, by) = chart.backend_coord(&(x0, c));
                root.draw(&PathElement::new(
                    vec![(bx - px(4.0 * s), by), (bx, by)],
                    mark,
                ))
                .map_err(err)?;
                if by as f64 + 0.6 * tick_font > last_top {
                    continue;
                }
                last_top = by as f64 - 0.6 * tick_font;
                root.draw(&Text::new(
                    tick(c),
                    (bx - px(6.0 * s), by),
                    font.pos(Pos::new(HPos::Right, VPos::Center)),
                ))
                .map_err(err)?;
            }
        }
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
        let (pxr, pyr) = chart.plotting_area().get_pixel_range();
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(px(8.0 * s))
            .margin_bottom(px(margin + x_area))
            .margin_right(px(8.0 * s))
            .y_label_area_size(px(60.0 * s))
            .build_cartesian_2d(0.0..1.0, zmin..(zmin + span))
            .map_err(err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&self.z_label)
            .label_style(("sans-serif", 11.0 * s))
            .axis_desc_style(("sans-serif", 12.0 * s))
            .y_labels(((plot_h / (11.0 * s * 2.6)).floor() as usize).clamp(2, 8))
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
        Ok(ChartView::new((pxr, pyr), (x0, x1), (y0, y1), false))
    }

    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, DrawError> {
        svg_document(width, height, |root| self.draw(root))
    }
}
