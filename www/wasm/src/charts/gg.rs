//! The g-g slice: a_x over a_y for one (v, g̃, μ), mirrored to both sides, points by status;
//! several speeds or friction scales overlaid in colours; a pinned result A dashed in the
//! same colours. Both axes in m/s² at one scale, so a circle is drawn as a circle.

use gggv::maneuver::Status;
use gggv::num::max_of;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    compare_legend, draw_error, draw_legend, envelope, equal_scale, extent, padded, same,
    series_color, DrawResult, GgOptions, Mapping, RunPoint,
};

/// Margin, and the label areas below and left of the plot [px].
const MARGIN: u32 = 12;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 52;

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    runs: &[RunPoint],
    pinned: &[RunPoint],
    o: &GgOptions,
) -> DrawResult<Mapping> {
    root.fill(&WHITE).map_err(draw_error)?;
    let in_slice = |r: &&RunPoint| same(r.gz, o.gz) && o.mus.iter().any(|&mu| same(r.mu, mu));
    let slice: Vec<&RunPoint> = runs.iter().filter(in_slice).collect();
    let slice_a: Vec<&RunPoint> = pinned.iter().filter(in_slice).collect();
    let both = || slice.iter().chain(slice_a.iter());
    let mu_max = max_of(f64::NEG_INFINITY, o.mus.iter().copied());
    let ay_max = max_of(
        o.circle.map_or(1.0, |c| c[0] * mu_max),
        both().filter(|r| r.feasible()).map(|r| r.ay),
    );
    let (ax_lo, ax_hi) = extent(both().map(|r| r.ax));
    let (x0, x1) = padded(-ay_max, ay_max);
    let (y0, y1) = padded(ax_lo, ax_hi);

    let mu_part = match o.mus.as_slice() {
        [1.0] => String::new(),
        [mu] => format!(", μ = {mu}"),
        _ => String::new(),
    };
    let title = match o.speeds.as_slice() {
        [v] if o.mus.len() == 1 => format!("g-g slice at v = {v} m/s, g̃ = {} m/s²{mu_part}", o.gz),
        [v] => format!("g-g slices at v = {v} m/s, g̃ = {} m/s²", o.gz),
        _ => format!("g-g slices at g̃ = {} m/s²{mu_part}", o.gz),
    };
    let title = if pinned.is_empty() {
        title
    } else {
        format!("{title}: A dashed, B solid")
    };
    let area = root
        .titled(&title, ("sans-serif", 17))
        .map_err(draw_error)?;
    // One scale on both axes: the plot's pixels per m/s² the same across and up.
    let (w, h) = area.dim_in_pixel();
    let plot = (
        w.saturating_sub(2 * MARGIN + Y_LABELS).max(1),
        h.saturating_sub(2 * MARGIN + X_LABELS).max(1),
    );
    // Room for the legend above the envelope (upper right), so it never hides a point: one
    // row per series and marker kind, about 17 px each.
    let rows = o.mus.len() * o.speeds.len()
        + 3
        + usize::from(o.circle.is_some())
        + usize::from(slice.iter().any(|r| r.status == Status::Failed))
        + if pinned.is_empty() { 0 } else { 2 };
    let legend_px = 17.0 * rows as f64 + 16.0;
    let ((mut x0, mut x1), (mut y0, mut y1)) = equal_scale((x0, x1), (y0, y1), plot);
    for _ in 0..3 {
        let per_px = (y1 - y0) / f64::from(plot.1);
        let free_px = (y1 - ax_hi.max(y0)) / per_px;
        if free_px >= legend_px || !free_px.is_finite() {
            break;
        }
        let grown = y1 + (legend_px - free_px) * per_px;
        ((x0, x1), (y0, y1)) = equal_scale((x0, x1), (y0, grown), plot);
    }
    let mut chart = ChartBuilder::on(&area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc("lateral acceleration a_y [m/s²]")
        .y_desc("longitudinal acceleration a_x [m/s²]")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(draw_error)?;

    if let Some([a_max, drag]) = o.circle {
        let grey = RGBColor(175, 175, 175);
        for (k, &mu) in o.mus.iter().enumerate() {
            let n = 200;
            let radius = mu * a_max;
            let pts: Vec<(f64, f64)> = (0..=n)
                .map(|i| {
                    let t = std::f64::consts::PI * (2.0 * i as f64 / n as f64);
                    (radius * t.sin(), radius * t.cos() - drag)
                })
                .collect();
            let series = chart
                .draw_series(LineSeries::new(pts, grey.stroke_width(5)))
                .map_err(draw_error)?;
            if k == 0 {
                let formula = if o.mus == [1.0] {
                    "analytic: a_y = √(a_max² − (a_x + d)²)"
                } else {
                    "analytic: a_y = √((μ a_max)² − (a_x + d)²)"
                };
                series.label(formula).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], grey.stroke_width(5))
                });
            }
        }
    }

    // One series per (μ, v): colours in that order.
    let series: Vec<(f64, f64)> = o
        .mus
        .iter()
        .flat_map(|&mu| o.speeds.iter().map(move |&v| (mu, v)))
        .collect();
    for (i, &(mu, v)) in series.iter().enumerate() {
        let color = series_color(i);
        let label = if o.mus.len() > 1 && o.speeds.len() > 1 {
            format!("μ = {mu}, v = {v} m/s")
        } else if o.mus.len() > 1 {
            format!("μ = {mu}")
        } else {
            format!("v = {v} m/s")
        };
        let at_v = || slice.iter().filter(move |r| same(r.v, v) && same(r.mu, mu));
        let pinned_path = envelope(
            slice_a
                .iter()
                .filter(|r| same(r.v, v) && same(r.mu, mu))
                .copied(),
        );
        if pinned_path.len() > 2 {
            chart
                .draw_series(DashedLineSeries::new(
                    pinned_path,
                    7,
                    5,
                    color.stroke_width(2),
                ))
                .map_err(draw_error)?;
        }
        let path = envelope(at_v().copied());
        if path.len() > 2 {
            chart
                .draw_series(LineSeries::new(path, color.stroke_width(2)))
                .map_err(draw_error)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        let under = at_v().filter(|r| r.status == Status::Understeer && r.ay.is_finite());
        chart
            .draw_series(under.flat_map(|r| {
                [
                    Circle::new((r.ay, r.ax), 3, color.filled()),
                    Circle::new((-r.ay, r.ax), 3, color.filled()),
                ]
            }))
            .map_err(draw_error)?;
        let over = at_v().filter(|r| r.status == Status::Oversteer && r.ay.is_finite());
        chart
            .draw_series(over.flat_map(|r| {
                [
                    TriangleMarker::new((r.ay, r.ax), 5, color.filled()),
                    TriangleMarker::new((-r.ay, r.ax), 5, color.filled()),
                ]
            }))
            .map_err(draw_error)?;
        let infeasible = at_v().filter(|r| r.status == Status::Infeasible);
        chart
            .draw_series(
                infeasible.map(|r| Cross::new((0.0, r.ax), 4, RGBColor(200, 0, 0).stroke_width(2))),
            )
            .map_err(draw_error)?;
        let failed = at_v().filter(|r| r.status == Status::Failed);
        chart
            .draw_series(
                failed.map(|r| Cross::new((0.0, r.ax), 4, RGBColor(120, 120, 120).stroke_width(1))),
            )
            .map_err(draw_error)?;
    }
    // Legend entries for the markers (empty series that only carry a label).
    let red = RGBColor(200, 0, 0);
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(draw_error)?
        .label("understeer limit")
        .legend(|(x, y)| Circle::new((x + 9, y), 3, BLACK.filled()));
    chart
        .draw_series(std::iter::empty::<TriangleMarker<(f64, f64), i32>>())
        .map_err(draw_error)?
        .label("oversteer limit")
        .legend(|(x, y)| TriangleMarker::new((x + 9, y), 5, BLACK.filled()));
    chart
        .draw_series(std::iter::empty::<Cross<(f64, f64), i32>>())
        .map_err(draw_error)?
        .label("infeasible a_x (at a_y = 0)")
        .legend(move |(x, y)| Cross::new((x + 9, y), 4, red.stroke_width(2)));
    if !pinned.is_empty() {
        compare_legend(&mut chart)?;
    }
    if slice.iter().any(|r| r.status == Status::Failed) {
        chart
            .draw_series(std::iter::empty::<Cross<(f64, f64), i32>>())
            .map_err(draw_error)?
            .label("failed run (at a_y = 0)")
            .legend(|(x, y)| Cross::new((x + 9, y), 4, RGBColor(120, 120, 120).stroke_width(1)));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(draw_error)?;

    Ok(Mapping::of(&chart, [x0, x1], [y0, y1]).titled(title))
}
