//! Heat maps: a two-parameter sweep as coloured cells with a colour bar.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{finite_range, svg_document, tick, ChartView, DrawError};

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

    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, DrawError> {
        svg_document(width, height, |root| self.draw(root))
    }
}
