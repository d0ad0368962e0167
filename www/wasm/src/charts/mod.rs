//! The page's charts, each written once over any plotters `DrawingBackend`: drawn on a page
//! canvas and, for downloads, into an SVG string. Each returns the mapping between its plot
//! area and data coordinates, from which [`pick`] finds the run under a mouse position.

mod diff;
mod gg;
mod holds;
mod kappa;
mod pick;
mod surface;
mod timeseries;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

use crate::records::{status_of, Field, RECORD_STRIDE};
use gggv::maneuver::Status;

pub use pick::{pick_gg, pick_kappa};

/// A run as the charts see it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RunPoint {
    pub gz: f64,
    pub mu: f64,
    pub v: f64,
    pub ax: f64,
    pub status: Status,
    pub ay: f64,
    pub kappa: f64,
}

impl RunPoint {
    pub fn feasible(&self) -> bool {
        self.status.is_feasible() && self.ay.is_finite()
    }

    /// Whether the run belongs to the g̃ and (when given) the μ of a chart.
    pub fn in_slice(&self, gz: f64, mu: Option<f64>) -> bool {
        same(self.gz, gz) && mu.is_none_or(|mu| same(self.mu, mu))
    }
}

/// Equal up to the rounding of a value that went through JSON.
pub(crate) fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs())
}

/// ", μ = 0.8" for a chart of one μ, "" for a chart of every μ (or of a sweep without μ).
pub(crate) fn mu_label(mu: Option<f64>) -> String {
    mu.map_or(String::new(), |mu| format!(", μ = {mu}"))
}

fn one_mu() -> Vec<f64> {
    vec![1.0]
}

/// The finished runs among `records` (unfinished ones have a NaN status).
pub(crate) fn parse_records(records: &[f64]) -> Vec<RunPoint> {
    records
        .chunks_exact(RECORD_STRIDE)
        .filter_map(run_point)
        .collect()
}

/// The run of one record, `None` while it is unfinished.
pub(crate) fn run_point(r: &[f64]) -> Option<RunPoint> {
    Some(RunPoint {
        gz: Field::GzMps2.in_record(r),
        mu: Field::Mu.in_record(r),
        v: Field::VMps.in_record(r),
        ax: Field::AxMps2.in_record(r),
        status: status_of(Field::Status.in_record(r))?,
        ay: Field::AyCorrMps2.in_record(r),
        kappa: Field::KappaMps2PerRad.in_record(r),
    })
}

/// Plot area in canvas pixels and the data range it shows, and the chart's title (for the
/// file names of its downloads). The page hands it back to find the run under the mouse
/// ([`pick`]).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Mapping {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
    pub x: [f64; 2],
    pub y: [f64; 2],
    #[serde(default)]
    pub title: String,
}

impl Mapping {
    /// The mapping of a 2-D chart whose axes show `x` and `y`.
    pub(crate) fn of<DB: DrawingBackend>(
        chart: &Chart2d<'_, DB>,
        x: [f64; 2],
        y: [f64; 2],
    ) -> Self {
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        Mapping {
            left: xr.start,
            right: xr.end,
            top: yr.start,
            bottom: yr.end,
            x,
            y,
            title: String::new(),
        }
    }

    /// The mapping with the chart's title.
    pub(crate) fn titled(self, title: impl Into<String>) -> Self {
        Mapping {
            title: title.into(),
            ..self
        }
    }
}

// The charts sort with these named functions, not closures: each closure (and each inside a
// function generic over the drawing backend) would compile its own copy of the sort.

/// Orders runs by a_x.
pub(crate) fn by_ax(a: &&RunPoint, b: &&RunPoint) -> std::cmp::Ordering {
    a.ax.total_cmp(&b.ax)
}

/// Orders points by x.
pub(crate) fn by_x(a: &(f64, f64), b: &(f64, f64)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0)
}

/// The closed envelope of one speed's feasible runs in (a_y, a_x): the right side upwards,
/// the left side back down, closed at a_y = 0 (empty for fewer than two feasible runs).
pub(crate) fn envelope<'a>(runs: impl Iterator<Item = &'a RunPoint>) -> Vec<(f64, f64)> {
    let mut feasible: Vec<&RunPoint> = runs.filter(|r| r.feasible()).collect();
    if feasible.len() < 2 {
        return Vec::new();
    }
    feasible.sort_by(by_ax);
    let (first, last) = (feasible[0].ax, feasible[feasible.len() - 1].ax);
    let mut path = vec![(0.0, first)];
    path.extend(feasible.iter().map(|r| (r.ay, r.ax)));
    path.push((0.0, last));
    path.extend(feasible.iter().rev().map(|r| (-r.ay, r.ax)));
    path.push((0.0, first));
    path
}

/// Widens the x or the y range about its centre so that both axes have the same scale on a
/// plot of `plot` = (width, height) pixels: one m/s² is as long across as up.
pub(crate) fn equal_scale(
    x: (f64, f64),
    y: (f64, f64),
    plot: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(plot.0.max(1)), f64::from(plot.1.max(1)));
    let per_px = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let widen = |(lo, hi): (f64, f64), px: f64| {
        let mid = 0.5 * (lo + hi);
        let half = 0.5 * per_px * px;
        (mid - half, mid + half)
    };
    (widen(x, w), widen(y, h))
}

/// The legend entries of a comparison: A dashed, B solid.
pub(crate) fn compare_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> DrawResult<()>
where
    CT::From: Clone + 'static,
{
    let grey = RGBColor(60, 60, 60);
    chart
        .draw_series(std::iter::empty::<PathElement<CT::From>>())
        .map_err(draw_error)?
        .label("A: pinned result (dashed)")
        .legend(move |(x, y)| {
            plotters::element::DashedPathElement::new(
                vec![(x, y), (x + 18, y)],
                5,
                3,
                grey.stroke_width(2),
            )
        });
    chart
        .draw_series(std::iter::empty::<PathElement<CT::From>>())
        .map_err(draw_error)?
        .label("B: current result (solid)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], grey.stroke_width(2)));
    Ok(())
}

/// A 2-D chart over f64 axes.
pub(crate) type Chart2d<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws the legend box of a chart at `position`, in the style every chart shares.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> DrawResult<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(draw_error)
}

/// One colour per speed (colour-blind-friendly order).
pub(crate) fn series_color(i: usize) -> RGBColor {
    const COLORS: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(86, 180, 233),
        RGBColor(230, 159, 0),
        RGBColor(120, 120, 120),
        RGBColor(240, 228, 66),
    ];
    COLORS[i % COLORS.len()]
}

/// A drawable axis range: `lo..hi` when it has width, ±1 around a single value, 0..1 for no
/// data at all (an empty slice while the sweep runs). Plotters must never see an infinite
/// range: it would look for tick marks forever.
pub(crate) fn finite_range(lo: f64, hi: f64) -> (f64, f64) {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 1.0, lo + 1.0)
    } else {
        (0.0, 1.0)
    }
}

pub(crate) use gggv::num::extent;

/// Margin added around a data range so markers are not cut.
pub(crate) fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() && lo == hi {
        // One value (a grid with one a_x): around it, not around 0.
        (lo - 1.0, hi + 1.0)
    } else {
        (-1.0, 1.0)
    };
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

type DrawResult<T> = Result<T, String>;

fn draw_error<E: std::fmt::Debug>(e: E) -> String {
    format!("cannot draw the chart: {e:?}")
}

/// Options of the g-g slice.
#[derive(Clone, Debug, Deserialize)]
pub(crate) struct GgOptions {
    /// The g̃ of the slice [m/s²].
    pub gz: f64,
    /// Speeds to draw (one, or all for the overlay) [m/s].
    pub speeds: Vec<f64>,
    /// Friction scales to draw (one, or several overlaid) [–]; default `[1]`.
    #[serde(default = "one_mu")]
    pub mus: Vec<f64>,
    /// The analytic circle (a_max, drag) of the validation model at μ = 1, when it applies
    /// (drawn with radius μ·a_max for each μ).
    pub circle: Option<[f64; 2]>,
}

/// Options of the κ inspector.
#[derive(Clone, Debug, Deserialize)]
pub(crate) struct KappaOptions {
    /// The g̃ whose speeds are shown [m/s²].
    pub gz: f64,
    /// The μ shown (every μ when absent).
    #[serde(default)]
    pub mu: Option<f64>,
    /// Index of the highlighted run among all records, if any.
    pub highlight: Option<usize>,
}

/// Options of the 3-D view.
#[derive(Clone, Debug, Deserialize)]
pub(crate) struct SurfaceOptions {
    /// The g̃ shown [m/s²].
    pub gz: f64,
    /// The μ shown (every μ when absent).
    #[serde(default)]
    pub mu: Option<f64>,
    /// Rotation about the vertical axis [rad].
    pub yaw: f64,
    /// Tilt [rad].
    pub pitch: f64,
}

/// Options of the comparison's difference view.
#[derive(Clone, Debug, Deserialize)]
pub(crate) struct DiffOptions {
    /// The g̃ shown [m/s²].
    pub gz: f64,
    /// The μ shown (every μ when absent).
    #[serde(default)]
    pub mu: Option<f64>,
    /// The speeds of B, in order: they give the colours.
    pub speeds: Vec<f64>,
}

/// Options of the held-steering tests' chart.
#[derive(Clone, Debug, Default, Deserialize)]
pub(crate) struct HoldsOptions {
    /// The limit the search found, as a_y·cosβ [m/s²] (the run's `ay_vf_mps2`), drawn as a
    /// dashed line; none for a run without one.
    #[serde(default)]
    pub limit_ay_vf_mps2: Option<f64>,
}

fn parse<T: for<'de> Deserialize<'de>>(json: &str, what: &str) -> Result<T, JsError> {
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("bad {what} options: {e}")))
}

fn canvas_area(
    canvas: web_sys::HtmlCanvasElement,
) -> Result<DrawingArea<CanvasBackend, Shift>, JsError> {
    CanvasBackend::with_canvas_object(canvas)
        .map(|b| b.into_drawing_area())
        .ok_or_else(|| JsError::new("this browser gives no 2-D context for the chart canvas"))
}

/// Draws a chart on a canvas, returning its mapping as JSON.
fn on_canvas<T: Serialize>(
    canvas: web_sys::HtmlCanvasElement,
    draw: impl FnOnce(DrawingArea<CanvasBackend, Shift>) -> DrawResult<T>,
) -> Result<String, JsError> {
    let area = canvas_area(canvas)?;
    let mapping = draw(area).map_err(|e| JsError::new(&e))?;
    Ok(serde_json::to_string(&mapping).expect("serialises"))
}

/// Draws a chart into an SVG document of `width × height` pixels.
fn to_svg<T>(
    width: u32,
    height: u32,
    draw: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> DrawResult<T>,
) -> Result<String, JsError> {
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        draw(area).map_err(|e| JsError::new(&e))?;
    }
    Ok(svg)
}

// Each chart takes the records of the current result and those of a pinned result A
// (`pinned`, empty when nothing is pinned), and returns its mapping (with its title) as JSON.

/// The g-g slice on a canvas.
#[wasm_bindgen(js_name = drawGg)]
pub fn draw_gg(
    canvas: web_sys::HtmlCanvasElement,
    records: &[f64],
    pinned: &[f64],
    options: &str,
) -> Result<String, JsError> {
    let o: GgOptions = parse(options, "g-g")?;
    let (runs, runs_a) = (parse_records(records), parse_records(pinned));
    on_canvas(canvas, |a| gg::draw(a, &runs, &runs_a, &o))
}

/// The g-g slice as SVG.
#[wasm_bindgen(js_name = svgGg)]
pub fn svg_gg(
    records: &[f64],
    pinned: &[f64],
    options: &str,
    width: u32,
    height: u32,
) -> Result<String, JsError> {
    let o: GgOptions = parse(options, "g-g")?;
    let (runs, runs_a) = (parse_records(records), parse_records(pinned));
    to_svg(width, height, |a| gg::draw(a, &runs, &runs_a, &o))
}

/// The κ inspector on a canvas.
#[wasm_bindgen(js_name = drawKappa)]
pub fn draw_kappa(
    canvas: web_sys::HtmlCanvasElement,
    records: &[f64],
    pinned: &[f64],
    options: &str,
) -> Result<String, JsError> {
    let o: KappaOptions = parse(options, "κ")?;
    on_canvas(canvas, |a| kappa::draw(a, records, pinned, &o))
}

/// The κ inspector as SVG.
#[wasm_bindgen(js_name = svgKappa)]
pub fn svg_kappa(
    records: &[f64],
    pinned: &[f64],
    options: &str,
    width: u32,
    height: u32,
) -> Result<String, JsError> {
    let o: KappaOptions = parse(options, "κ")?;
    to_svg(width, height, |a| kappa::draw(a, records, pinned, &o))
}

/// The 3-D g-g-g-v view on a canvas.
#[wasm_bindgen(js_name = drawSurface)]
pub fn draw_surface(
    canvas: web_sys::HtmlCanvasElement,
    records: &[f64],
    pinned: &[f64],
    options: &str,
) -> Result<String, JsError> {
    let o: SurfaceOptions = parse(options, "3-D")?;
    let (runs, runs_a) = (parse_records(records), parse_records(pinned));
    on_canvas(canvas, |a| surface::draw(a, &runs, &runs_a, &o))
}

/// The 3-D g-g-g-v view as SVG.
#[wasm_bindgen(js_name = svgSurface)]
pub fn svg_surface(
    records: &[f64],
    pinned: &[f64],
    options: &str,
    width: u32,
    height: u32,
) -> Result<String, JsError> {
    let o: SurfaceOptions = parse(options, "3-D")?;
    let (runs, runs_a) = (parse_records(records), parse_records(pinned));
    to_svg(width, height, |a| surface::draw(a, &runs, &runs_a, &o))
}

/// The comparison's difference view a_y,max(B) − a_y,max(A) on a canvas: returns its
/// mapping, title and `differences` ([v, a_x, Δa_y] each) as JSON.
#[wasm_bindgen(js_name = drawDiff)]
pub fn draw_diff(
    canvas: web_sys::HtmlCanvasElement,
    records: &[f64],
    pinned: &[f64],
    options: &str,
) -> Result<String, JsError> {
    let o: DiffOptions = parse(options, "difference")?;
    let (runs, runs_a) = (parse_records(records), parse_records(pinned));
    on_canvas(canvas, |a| diff::draw(a, &runs, &runs_a, &o))
}

/// The difference view as SVG.
#[wasm_bindgen(js_name = svgDiff)]
pub fn svg_diff(
    records: &[f64],
    pinned: &[f64],
    options: &str,
    width: u32,
    height: u32,
) -> Result<String, JsError> {
    let o: DiffOptions = parse(options, "difference")?;
    let (runs, runs_a) = (parse_records(records), parse_records(pinned));
    to_svg(width, height, |a| diff::draw(a, &runs, &runs_a, &o))
}

/// A single run's time series on a canvas: `columns` is `SingleRun.flat()` (the columns of
/// `SingleRun.columnNames()` one after the other), `phase` its phase codes.
#[wasm_bindgen(js_name = drawTimeSeries)]
pub fn draw_time_series(
    canvas: web_sys::HtmlCanvasElement,
    columns: &[f64],
    phase: &[u8],
) -> Result<String, JsError> {
    on_canvas(canvas, |a| timeseries::draw(a, columns, phase))
}

/// A single run's time series as SVG.
#[wasm_bindgen(js_name = svgTimeSeries)]
pub fn svg_time_series(
    columns: &[f64],
    phase: &[u8],
    width: u32,
    height: u32,
) -> Result<String, JsError> {
    to_svg(width, height, |a| timeseries::draw(a, columns, phase))
}

/// A single run's held-steering tests on a canvas: `holds` is `SingleRun.holds()`. Returns
/// the mapping, title and `lines` (each hold's `delta_rad`, `verdict`, `samples`, `label`, in
/// hold order) as JSON.
#[wasm_bindgen(js_name = drawHolds)]
pub fn draw_holds(
    canvas: web_sys::HtmlCanvasElement,
    holds: &[f64],
    options: &str,
) -> Result<String, JsError> {
    let o: HoldsOptions = parse(options, "hold")?;
    let lines = holds::parse(holds).map_err(|e| JsError::new(&e))?;
    on_canvas(canvas, |a| holds::draw(a, &lines, &o))
}

/// A single run's held-steering tests as SVG.
#[wasm_bindgen(js_name = svgHolds)]
pub fn svg_holds(holds: &[f64], options: &str, width: u32, height: u32) -> Result<String, JsError> {
    let o: HoldsOptions = parse(options, "hold")?;
    let lines = holds::parse(holds).map_err(|e| JsError::new(&e))?;
    to_svg(width, height, |a| holds::draw(a, &lines, &o))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An empty slice (no run finished yet) must still give a finite axis: plotters looks for
    /// tick marks forever on an infinite range, which froze the page mid-sweep.
    #[test]
    fn axis_ranges_are_always_finite() {
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        assert_eq!(finite_range(empty.0, empty.1), (0.0, 1.0));
        assert_eq!(finite_range(40.0, 40.0), (39.0, 41.0));
        assert_eq!(finite_range(30.0, 50.0), (30.0, 50.0));
        let (lo, hi) = padded(empty.0, empty.1);
        assert!(lo.is_finite() && hi.is_finite() && hi > lo);
        // One value: the range holds it.
        let (lo, hi) = padded(-9.0, -9.0);
        assert!(lo < -9.0 && hi > -9.0, "{lo} {hi}");
    }

    /// The g-g slice has one scale on both axes: its mapping's pixels per m/s² are the same
    /// across and up (to a pixel's rounding), for a wide and a tall chart.
    #[test]
    fn the_gg_slice_has_equal_scales() {
        let runs: Vec<RunPoint> = [-20.0, -10.0, 0.0, 5.0]
            .iter()
            .map(|&ax| RunPoint {
                gz: 9.81,
                mu: 1.0,
                v: 40.0,
                ax,
                status: Status::Understeer,
                ay: 12.0,
                kappa: f64::NAN,
            })
            .collect();
        let o = GgOptions {
            gz: 9.81,
            speeds: vec![40.0],
            mus: vec![1.0],
            circle: None,
        };
        for (w, h) in [(900, 680), (600, 900)] {
            let mut svg = String::new();
            let m = {
                let area = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                gg::draw(area, &runs, &[], &o).unwrap()
            };
            let sx = f64::from(m.right - m.left) / (m.x[1] - m.x[0]);
            let sy = f64::from(m.bottom - m.top) / (m.y[1] - m.y[0]);
            assert!(
                (sx / sy - 1.0).abs() < 0.01,
                "{w}×{h}: {sx} vs {sy} px per m/s²"
            );
            // The envelope is inside.
            assert!(m.x[0] <= -12.0 && m.x[1] >= 12.0 && m.y[0] <= -20.0 && m.y[1] >= 5.0);
            assert!(
                m.title.starts_with("g-g slice at v = 40 m/s"),
                "{}",
                m.title
            );
        }
    }

    /// The hold chart draws one line per hold of an oversteer run, in its verdict's colour,
    /// each labelled with its held δ (MF52 at v = 30, a_x = −9).
    #[test]
    fn the_hold_chart_draws_every_hold() {
        let setup = gggv::setup::Setup::from_text(
            r#"{"model": "ocd-mf52", "grid": {"gz": "9.81", "v": "30", "ax": "-9"}}"#,
            "test",
            None,
            None,
        )
        .unwrap();
        let prepared = gggv::sweep::Prepared::new(&setup).unwrap();
        let mut ts = gggv::maneuver::TimeSeries::default();
        let r = prepared.run_one(0, Some(&mut ts), None);
        let flat = crate::records::series(&r, &ts).holds();
        let lines = holds::parse(&flat).unwrap();
        let tests = &r.limit.as_ref().unwrap().holds;
        assert_eq!(lines.len(), tests.len());
        let o = HoldsOptions {
            limit_ay_vf_mps2: r.ay_vf_mps2,
        };
        let mut svg = String::new();
        let drawn = {
            let area = SVGBackend::with_string(&mut svg, (900, 500)).into_drawing_area();
            holds::draw(area, &lines, &o).unwrap()
        };
        assert_eq!(drawn.lines.len(), tests.len());
        for (k, (line, test)) in drawn.lines.iter().zip(tests).enumerate() {
            assert_eq!(line.delta_rad, test.delta_rad);
            let verdict = serde_json::to_value(test.verdict).unwrap();
            assert_eq!(line.verdict, verdict.as_str().unwrap());
            assert!(svg.contains(&format!("\n{}: δ = {:.6} rad\n", k + 1, test.delta_rad)));
        }
        // One polyline per hold and per legend entry, in the verdicts' colours.
        let count = |rgb: &str| svg.matches(&format!("stroke=\"{rgb}\"")).count();
        let steady = tests
            .iter()
            .filter(|h| h.verdict == gggv::maneuver::Verdict::Steady);
        assert!(count("#009E73") > steady.count());
        assert!(count("#D55E00") > 0);
        assert!(svg.contains("the limit found: a_y·cosβ = "));
        assert!(drawn.mapping.x[0] == 0.0 && drawn.mapping.y[1] > 7.0);
        // Nothing to draw is no error.
        let mut empty = String::new();
        let area = SVGBackend::with_string(&mut empty, (900, 500)).into_drawing_area();
        assert!(holds::draw(area, &[], &HoldsOptions::default()).is_ok());
        assert!(holds::parse(&[3.0, 0.01]).is_err());
    }
}
