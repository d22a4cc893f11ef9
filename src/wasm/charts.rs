//! The charts' bindings (main thread only: plotters measures text through `window()`): line
//! charts and heat maps drawn on a canvas or written as SVG, and the view that maps a canvas
//! pixel back to data for hover read-outs.

use super::throw;
use crate::plot::{self, LineChart, Marker};
use crate::Error;
use plotters::prelude::IntoDrawingArea;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::CanvasRenderingContext2d;

/// plotters' canvas backend with text measured by the canvas (`measureText`). plotters' own
/// measurement on wasm32 appends a `<span>` to the page and reads its size back, a forced layout
/// of the whole page for every label, title size tried and legend entry: with a full results
/// page that was a third of the time a chart took to draw. The canvas measures in the font
/// `draw_text` sets, so the width is the one drawn; both round to whole pixels.
struct Canvas {
    inner: CanvasBackend,
    context: Option<CanvasRenderingContext2d>,
}

// Text measured before, by font and text: the same tick labels, titles and legends come back
// at every drawing, and each measurement makes the canvas parse its font again. The browser's
// fonts do not change while the page is open; the cache is emptied when it is full.
const MEASURED_MAX: usize = 4096;
thread_local! {
    static MEASURED: std::cell::RefCell<std::collections::HashMap<(String, String), (u32, u32)>> =
        std::cell::RefCell::new(std::collections::HashMap::new());
}

impl DrawingBackend for Canvas {
    type ErrorType = <CanvasBackend as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_text(text, style, pos)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let Some(g) = &self.context else {
            return self.inner.estimate_text_size(text, style);
        };
        // The font string of plotters-canvas's draw_text.
        let font = format!(
            "{} {}px {}",
            style.style().as_str(),
            style.size(),
            style.family().as_str(),
        );
        let key = (font, text.to_string());
        if let Some(size) = MEASURED.with(|m| m.borrow().get(&key).copied()) {
            return Ok(size);
        }
        g.set_font(&key.0);
        match g.measure_text(text) {
            Ok(m) => {
                let height = m.font_bounding_box_ascent() + m.font_bounding_box_descent();
                let height = if height > 0.0 {
                    height
                } else {
                    1.15 * style.size()
                };
                let size = (m.width().round() as u32, height.round() as u32);
                MEASURED.with(|m| {
                    let mut m = m.borrow_mut();
                    if m.len() >= MEASURED_MAX {
                        m.clear();
                    }
                    m.insert(key, size);
                });
                Ok(size)
            }
            Err(_) => self.inner.estimate_text_size(text, style),
        }
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }
}

/// Draw a chart on a canvas element (main thread only) and keep its pixel/data mapping.
fn draw_on_canvas(
    canvas: web_sys::HtmlCanvasElement,
    draw: impl FnOnce(
        &plotters::drawing::DrawingArea<Canvas, plotters::coord::Shift>,
    ) -> Result<plot::ChartView, plot::DrawError>,
) -> Result<ChartViewJs, JsValue> {
    // The same context object plotters-canvas draws on (a canvas has one 2D context).
    let context = canvas
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into::<CanvasRenderingContext2d>().ok());
    let inner = CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| throw(Error::internal("no 2D context on the canvas")))?;
    let root = Canvas { inner, context }.into_drawing_area();
    let view = draw(&root).map_err(throw)?;
    Ok(ChartViewJs { view })
}

/// A heat map of a two-parameter sweep.
#[wasm_bindgen(js_name = HeatMap)]
pub struct HeatMapJs {
    map: plot::HeatMap,
}

#[wasm_bindgen(js_class = HeatMap)]
impl HeatMapJs {
    /// `z` is row-major: `z[iy * xs.length + ix]`.
    #[wasm_bindgen(constructor)]
    pub fn new(
        title: &str,
        x_label: &str,
        y_label: &str,
        z_label: &str,
        xs: &[f64],
        ys: &[f64],
        z: &[f64],
    ) -> HeatMapJs {
        HeatMapJs {
            map: plot::HeatMap {
                title: title.into(),
                x_label: x_label.into(),
                y_label: y_label.into(),
                z_label: z_label.into(),
                xs: xs.to_vec(),
                ys: ys.to_vec(),
                z: z.to_vec(),
                ..Default::default()
            },
        }
    }

    /// Device pixels per CSS pixel of the canvas (fonts, lines and margins grow by it).
    #[wasm_bindgen(js_name = setScale)]
    pub fn set_scale(&mut self, scale: f64) {
        self.map.scale = scale;
    }

    /// Axes that count things (tools): ticks at whole numbers only.
    #[wasm_bindgen(js_name = setIntegerAxes)]
    pub fn set_integer_axes(&mut self, x: bool, y: bool) {
        self.map.x_integer = x;
        self.map.y_integer = y;
    }

    pub fn draw(&self, canvas: web_sys::HtmlCanvasElement) -> Result<ChartViewJs, JsValue> {
        draw_on_canvas(canvas, |root| self.map.draw(root))
    }

    #[wasm_bindgen(js_name = toSvg)]
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, JsValue> {
        self.map.to_svg(width, height).map_err(throw)
    }
}

/// A line chart to draw on a canvas (main thread) or export as SVG.
#[wasm_bindgen(js_name = LineChart)]
pub struct LineChartJs {
    chart: LineChart,
}

#[wasm_bindgen(js_class = LineChart)]
impl LineChartJs {
    #[wasm_bindgen(constructor)]
    pub fn new(title: &str, x_label: &str, y_label: &str) -> LineChartJs {
        LineChartJs {
            chart: LineChart::new(title, x_label, y_label),
        }
    }

    /// Add a series; `color` is "#rrggbb" (a palette colour if it does not parse).
    #[wasm_bindgen(js_name = addSeries)]
    pub fn add_series(&mut self, name: &str, x: &[f64], y: &[f64], color: &str, dashed: bool) {
        let c = plot::parse_color(color)
            .unwrap_or(plot::PALETTE[self.chart.series.len() % plot::PALETTE.len()]);
        self.chart
            .add_series(name, x.to_vec(), y.to_vec(), c, dashed);
    }

    /// A series of dots (measured readings); `color` as for `addSeries`.
    #[wasm_bindgen(js_name = addPoints)]
    pub fn add_points(&mut self, name: &str, x: &[f64], y: &[f64], color: &str) {
        let c = plot::parse_color(color)
            .unwrap_or(plot::PALETTE[self.chart.series.len() % plot::PALETTE.len()]);
        self.chart.add_points(name, x.to_vec(), y.to_vec(), c);
    }

    /// A labelled vertical line at x.
    #[wasm_bindgen(js_name = addMarker)]
    pub fn add_marker(&mut self, x: f64, label: &str) {
        self.chart.markers.push(Marker {
            x,
            label: label.into(),
        });
    }

    #[wasm_bindgen(js_name = setYReversed)]
    pub fn set_y_reversed(&mut self, reversed: bool) {
        self.chart.y_reversed = reversed;
    }

    #[wasm_bindgen(js_name = setEqualAspect)]
    pub fn set_equal_aspect(&mut self, equal: bool) {
        self.chart.equal_aspect = equal;
    }

    /// An x axis that counts things (tools): ticks at whole numbers only.
    #[wasm_bindgen(js_name = setXInteger)]
    pub fn set_x_integer(&mut self, integer: bool) {
        self.chart.x_integer = integer;
    }

    /// Device pixels per CSS pixel of the canvas (fonts, lines and margins grow by it).
    #[wasm_bindgen(js_name = setScale)]
    pub fn set_scale(&mut self, scale: f64) {
        self.chart.scale = scale;
    }

    /// Show only x in [x0, x1] (a zoom); x1 <= x0 shows everything.
    #[wasm_bindgen(js_name = setXWindow)]
    pub fn set_x_window(&mut self, x0: f64, x1: f64) {
        self.chart.x_window = (x1 > x0 && x0.is_finite() && x1.is_finite()).then_some((x0, x1));
    }

    /// Draw on a canvas element; returns the view for hover read-outs.
    pub fn draw(&self, canvas: web_sys::HtmlCanvasElement) -> Result<ChartViewJs, JsValue> {
        draw_on_canvas(canvas, |root| self.chart.draw(root))
    }

    /// The chart as an SVG document.
    #[wasm_bindgen(js_name = toSvg)]
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, JsValue> {
        self.chart.to_svg(width, height).map_err(throw)
    }
}

/// Pixel ↔ data mapping of a drawn chart.
#[wasm_bindgen(js_name = ChartView)]
pub struct ChartViewJs {
    view: plot::ChartView,
}

#[wasm_bindgen(js_class = ChartView)]
impl ChartViewJs {
    /// `[x, y]` in data units under the canvas pixel (px, py), or undefined outside the plot.
    #[wasm_bindgen(js_name = toData)]
    pub fn to_data(&self, px: f64, py: f64) -> Option<Box<[f64]>> {
        self.view
            .to_data(px, py)
            .map(|(x, y)| vec![x, y].into_boxed_slice())
    }

    /// `[left, top, width, height]` of the plot area in canvas pixels.
    #[wasm_bindgen(js_name = plotArea)]
    pub fn plot_area(&self) -> Box<[f64]> {
        let v = &self.view;
        vec![
            v.plot_left_px,
            v.plot_top_px,
            v.plot_width_px,
            v.plot_height_px,
        ]
        .into_boxed_slice()
    }

    /// `[x_min, x_max, y_min, y_max]` of the axes.
    #[wasm_bindgen(js_name = dataRange)]
    pub fn data_range(&self) -> Box<[f64]> {
        let v = &self.view;
        vec![v.x_min, v.x_max, v.y_min, v.y_max].into_boxed_slice()
    }
}
