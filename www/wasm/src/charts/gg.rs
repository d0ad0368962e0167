//! The g-g slice: a_x over a_y for one (v, g̃, μ), mirrored to both sides, points by status;
//! several speeds or friction scales overlaid in colours; a pinned result A dashed in the
//! same colours. Both axes in m/s² at one scale, so a circle is drawn as a circle.

use gggv::maneuver::Status;
use gggv::num::max_of;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    compare_legend, draw_error, draw_legend, envelope, equal_scale, extent, padded, same,
    series_color, Chart2d, DrawResult, GgOptions, Mapping, RunPoint,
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

    let title = title(o, !pinned.is_empty());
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

    if let Some(circle) = o.circle {
        draw_circles(&mut chart, circle, &o.mus)?;
    }

    // One series per (μ, v): colours in that order.
    let series: Vec<(f64, f64)> = o
        .mus
        .iter()
        .flat_map(|&mu| o.speeds.iter().map(move |&v| (mu, v)))
        .collect();
    for (i, &(mu, v)) in series.iter().enumerate() {
        let label = if o.mus.len() > 1 && o.speeds.len() > 1 {
            format!("μ = {mu}, v = {v} m/s")
        } else if o.mus.len() > 1 {
            format!("μ = {mu}")
        } else {
            format!("v = {v} m/s")
        };
        let mine = |r: &&&RunPoint| same(r.v, v) && same(r.mu, mu);
        let runs: Vec<&RunPoint> = slice.iter().filter(mine).copied().collect();
        let runs_a: Vec<&RunPoint> = slice_a.iter().filter(mine).copied().collect();
        draw_series(&mut chart, &runs, &runs_a, series_color(i), label)?;
    }
    marker_legend(
        &mut chart,
        !pinned.is_empty(),
        slice.iter().any(|r| r.status == Status::Failed),
    )?;
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(draw_error)?;

    Ok(Mapping::of(&chart, [x0, x1], [y0, y1]).titled(title))
}

/// The chart's title: the slice, and which result is dashed when one is pinned.
fn title(o: &GgOptions, pinned: bool) -> String {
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
    if pinned {
        format!("{title}: A dashed, B solid")
    } else {
        title
    }
}

/// The analytic friction circles `[a_max, drag]` of the validation model, one per μ.
fn draw_circles<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    [a_max, drag]: [f64; 2],
    mus: &[f64],
) -> DrawResult<()> {
    let grey = RGBColor(175, 175, 175);
    for (k, &mu) in mus.iter().enumerate() {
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
            let formula = if mus == [1.0] {
                "analytic: a_y = √(a_max² − (a_x + d)²)"
            } else {
                "analytic: a_y = √((μ a_max)² − (a_x + d)²)"
            };
            series.label(formula).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], grey.stroke_width(5))
            });
        }
    }
    Ok(())
}

/// One (μ, v) series in `color`: the pinned result's envelope dashed, this result's solid
/// (labelled), and its runs' markers by status.
fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    runs: &[&RunPoint],
    pinned: &[&RunPoint],
    color: RGBColor,
    label: String,
) -> DrawResult<()> {
    let pinned_path = envelope(pinned.iter().copied());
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
    let path = envelope(runs.iter().copied());
    if path.len() > 2 {
        chart
            .draw_series(LineSeries::new(path, color.stroke_width(2)))
            .map_err(draw_error)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    let with = |status: Status| {
        runs.iter()
            .filter(move |r| r.status == status && r.ay.is_finite())
    };
    chart
        .draw_series(with(Status::Understeer).flat_map(|r| {
            [
                Circle::new((r.ay, r.ax), 3, color.filled()),
                Circle::new((-r.ay, r.ax), 3, color.filled()),
            ]
        }))
        .map_err(draw_error)?;
    chart
        .draw_series(with(Status::Oversteer).flat_map(|r| {
            [
                TriangleMarker::new((r.ay, r.ax), 5, color.filled()),
                TriangleMarker::new((-r.ay, r.ax), 5, color.filled()),
            ]
        }))
        .map_err(draw_error)?;
    let infeasible = runs.iter().filter(|r| r.status == Status::Infeasible);
    chart
        .draw_series(
            infeasible.map(|r| Cross::new((0.0, r.ax), 4, RGBColor(200, 0, 0).stroke_width(2))),
        )
        .map_err(draw_error)?;
    let failed = runs.iter().filter(|r| r.status == Status::Failed);
    chart
        .draw_series(
            failed.map(|r| Cross::new((0.0, r.ax), 4, RGBColor(120, 120, 120).stroke_width(1))),
        )
        .map_err(draw_error)?;
    Ok(())
}

/// Legend entries for the markers (empty series that only carry a label), the pinned
/// result's, and the failed runs' where there are any.
fn marker_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart2d<'a, DB>,
    pinned: bool,
    failed: bool,
) -> DrawResult<()> {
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
    if pinned {
        compare_legend(chart)?;
    }
    if failed {
        chart
            .draw_series(std::iter::empty::<Cross<(f64, f64), i32>>())
            .map_err(draw_error)?
            .label("failed run (at a_y = 0)")
            .legend(|(x, y)| Cross::new((x + 9, y), 4, RGBColor(120, 120, 120).stroke_width(1)));
    }
    Ok(())
}
