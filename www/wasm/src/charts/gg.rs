//! The g-g slice: a_x over a_y for one (v, g̃), mirrored to both sides, points by status.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    draw_error, draw_legend, extent, padded, series_color, DrawResult, GgOptions, Mapping, RunPoint,
};

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs())
}

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    runs: &[RunPoint],
    o: &GgOptions,
) -> DrawResult<Mapping> {
    root.fill(&WHITE).map_err(draw_error)?;
    let slice: Vec<&RunPoint> = runs.iter().filter(|r| same(r.gz, o.gz)).collect();
    let ay_max = slice
        .iter()
        .filter(|r| r.feasible())
        .map(|r| r.ay)
        .fold(o.circle.map_or(1.0, |c| c[0]), f64::max);
    let (ax_lo, ax_hi) = extent(slice.iter().map(|r| r.ax));
    let (x0, x1) = padded(-ay_max, ay_max);
    let (y0, y1) = padded(ax_lo, ax_hi);

    let title = match o.speeds.as_slice() {
        [v] => format!("g-g slice at v = {v} m/s, g̃ = {} m/s²", o.gz),
        _ => format!("g-g slices at g̃ = {} m/s²", o.gz),
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(52)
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
        let n = 200;
        let pts: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let t = std::f64::consts::PI * (2.0 * i as f64 / n as f64);
                (a_max * t.sin(), a_max * t.cos() - drag)
            })
            .collect();
        chart
            .draw_series(LineSeries::new(
                pts,
                RGBColor(175, 175, 175).stroke_width(5),
            ))
            .map_err(draw_error)?
            .label("analytic: a_y = √(a_max² − (a_x + d)²)")
            .legend(|(x, y)| {
                PathElement::new(
                    vec![(x, y), (x + 18, y)],
                    RGBColor(175, 175, 175).stroke_width(5),
                )
            });
    }

    for (i, &v) in o.speeds.iter().enumerate() {
        let color = series_color(i);
        let mut feasible: Vec<&&RunPoint> = slice
            .iter()
            .filter(|r| same(r.v, v) && r.feasible())
            .collect();
        feasible.sort_by(|a, b| a.ax.total_cmp(&b.ax));
        if feasible.len() >= 2 {
            // The envelope: right side upwards, left side back down, closed at a_y = 0.
            let first = feasible[0].ax;
            let last = feasible[feasible.len() - 1].ax;
            let mut path = vec![(0.0, first)];
            path.extend(feasible.iter().map(|r| (r.ay, r.ax)));
            path.push((0.0, last));
            path.extend(feasible.iter().rev().map(|r| (-r.ay, r.ax)));
            path.push((0.0, first));
            chart
                .draw_series(LineSeries::new(path, color.stroke_width(2)))
                .map_err(draw_error)?
                .label(format!("v = {v} m/s"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        let at_v = || slice.iter().filter(move |r| same(r.v, v));
        let under = at_v().filter(|r| r.status == 0 && r.ay.is_finite());
        chart
            .draw_series(under.flat_map(|r| {
                [
                    Circle::new((r.ay, r.ax), 3, color.filled()),
                    Circle::new((-r.ay, r.ax), 3, color.filled()),
                ]
            }))
            .map_err(draw_error)?;
        let over = at_v().filter(|r| r.status == 1 && r.ay.is_finite());
        chart
            .draw_series(over.flat_map(|r| {
                [
                    TriangleMarker::new((r.ay, r.ax), 5, color.filled()),
                    TriangleMarker::new((-r.ay, r.ax), 5, color.filled()),
                ]
            }))
            .map_err(draw_error)?;
        let infeasible = at_v().filter(|r| r.status == 2);
        chart
            .draw_series(
                infeasible.map(|r| Cross::new((0.0, r.ax), 4, RGBColor(200, 0, 0).stroke_width(2))),
            )
            .map_err(draw_error)?;
        let failed = at_v().filter(|r| r.status == 3);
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
    draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    root.present().map_err(draw_error)?;

    Ok(Mapping::of(&chart, [x0, x1], [y0, y1]))
}
