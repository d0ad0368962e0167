//! The 3-D g-g-g-v view: the envelope of every speed at one g̃, in (a_y, a_x, v), rotatable;
//! a pinned result A dashed in the same colours. Each axis is named once, at its end; the
//! ticks carry numbers only.

use gggv::num::max_of;
use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    compare_legend, draw_error, draw_legend, envelope, extent, finite_range, mu_label,
    series_color, DrawResult, Mapping, RunPoint, SurfaceOptions,
};

/// Tick labels per axis (plotters' default).
const TICKS: usize = 10;

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    runs: &[RunPoint],
    pinned: &[RunPoint],
    o: &SurfaceOptions,
) -> DrawResult<Mapping> {
    root.fill(&WHITE).map_err(draw_error)?;
    let slice: Vec<&RunPoint> = runs.iter().filter(|r| r.in_slice(o.gz, o.mu)).collect();
    let slice_a: Vec<&RunPoint> = pinned.iter().filter(|r| r.in_slice(o.gz, o.mu)).collect();
    let both = || slice.iter().chain(slice_a.iter());
    let ay = max_of(1.0, both().filter(|r| r.feasible()).map(|r| r.ay));
    let (ax0, ax1) = extent(both().map(|r| r.ax));
    let (v0, v1) = extent(both().map(|r| r.v));
    let (ax0, ax1) = finite_range(ax0, ax1);
    let (v0, v1) = finite_range(v0, v1);
    let mut title = format!("g-g-g-v envelope at g̃ = {} m/s²{}", o.gz, mu_label(o.mu));
    if !pinned.is_empty() {
        title.push_str(": A dashed, B solid");
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{title} (drag to rotate)"), ("sans-serif", 17))
        .margin(10)
        .build_cartesian_3d(-ay..ay, ax0..ax1, v0..v1)
        .map_err(draw_error)?;
    chart.with_projection(|mut p| {
        p.yaw = o.yaw;
        p.pitch = o.pitch;
        p.scale = 0.8;
        p.into_matrix()
    });
    // Each axis is named once, in place of its middle tick's number (the ticks plotters
    // draws: its key points for 10 labels), so the name sits mid-axis whatever the rotation;
    // the other ticks carry numbers only.
    let middle_tick = |lo: f64, hi: f64| {
        let r: plotters::coord::types::RangedCoordf64 = (lo..hi).into();
        let ticks = r.key_points(BoldPoints(TICKS));
        ticks.get(ticks.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let middle = [
        middle_tick(-ay, ay),
        middle_tick(ax0, ax1),
        middle_tick(v0, v1),
    ];
    let named = |x: &f64, middle: f64, name: &str| {
        if *x == middle {
            name.to_string()
        } else {
            format!("{x:.0}")
        }
    };
    chart
        .configure_axes()
        .x_labels(TICKS)
        .y_labels(TICKS)
        .z_labels(TICKS)
        .light_grid_style(RGBColor(230, 230, 230))
        .max_light_lines(3)
        .x_formatter(&|x| named(x, middle[0], "a_y [m/s²]"))
        .y_formatter(&|y| named(y, middle[1], "a_x [m/s²]"))
        .z_formatter(&|z| named(z, middle[2], "v [m/s]"))
        .draw()
        .map_err(draw_error)?;
    let mut speeds: Vec<f64> = both().map(|r| r.v).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    for (i, &v) in speeds.iter().enumerate() {
        let color = series_color(i);
        let at = |r: &&&RunPoint| r.v == v;
        let path_a: Vec<(f64, f64, f64)> = envelope(slice_a.iter().filter(at).copied())
            .into_iter()
            .map(|(ay, ax)| (ay, ax, v))
            .collect();
        if !path_a.is_empty() {
            chart
                .draw_series(DashedLineSeries::new(path_a, 7, 5, color.stroke_width(2)))
                .map_err(draw_error)?;
        }
        let path: Vec<(f64, f64, f64)> = envelope(slice.iter().filter(at).copied())
            .into_iter()
            .map(|(ay, ax)| (ay, ax, v))
            .collect();
        if path.is_empty() {
            continue;
        }
        chart
            .draw_series(LineSeries::new(path, color.stroke_width(2)))
            .map_err(draw_error)?
            .label(format!("v = {v} m/s"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    if !pinned.is_empty() {
        compare_legend(&mut chart)?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(draw_error)?;
    Ok(Mapping::default().titled(title))
}
