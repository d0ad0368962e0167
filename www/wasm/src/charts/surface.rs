//! The 3-D g-g-g-v view: the envelope of every speed at one g̃, in (a_y, a_x, v), rotatable.

use gggv::num::max_of;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    draw_error, draw_legend, extent, finite_range, mu_label, series_color, DrawResult, RunPoint,
    SurfaceOptions,
};

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    runs: &[RunPoint],
    o: &SurfaceOptions,
) -> DrawResult<()> {
    root.fill(&WHITE).map_err(draw_error)?;
    let slice: Vec<&RunPoint> = runs.iter().filter(|r| r.in_slice(o.gz, o.mu)).collect();
    let ay = max_of(1.0, slice.iter().filter(|r| r.feasible()).map(|r| r.ay));
    let (ax0, ax1) = extent(slice.iter().map(|r| r.ax));
    let (v0, v1) = extent(slice.iter().map(|r| r.v));
    let (ax0, ax1) = finite_range(ax0, ax1);
    let (v0, v1) = finite_range(v0, v1);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "g-g-g-v envelope at g̃ = {} m/s²{} (drag to rotate)",
                o.gz,
                mu_label(o.mu)
            ),
            ("sans-serif", 17),
        )
        .margin(10)
        .build_cartesian_3d(-ay..ay, ax0..ax1, v0..v1)
        .map_err(draw_error)?;
    chart.with_projection(|mut p| {
        p.yaw = o.yaw;
        p.pitch = o.pitch;
        p.scale = 0.8;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .light_grid_style(RGBColor(230, 230, 230))
        .max_light_lines(3)
        .x_formatter(&|x| format!("a_y {x:.0}"))
        .y_formatter(&|y| format!("a_x {y:.0}"))
        .z_formatter(&|z| format!("v {z:.0}"))
        .draw()
        .map_err(draw_error)?;
    let mut speeds: Vec<f64> = slice.iter().map(|r| r.v).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    for (i, &v) in speeds.iter().enumerate() {
        let color = series_color(i);
        let mut f: Vec<&&RunPoint> = slice.iter().filter(|r| r.v == v && r.feasible()).collect();
        f.sort_by(|a, b| a.ax.total_cmp(&b.ax));
        if f.len() < 2 {
            continue;
        }
        let mut path = vec![(0.0, f[0].ax, v)];
        path.extend(f.iter().map(|r| (r.ay, r.ax, v)));
        path.push((0.0, f[f.len() - 1].ax, v));
        path.extend(f.iter().rev().map(|r| (-r.ay, r.ax, v)));
        path.push((0.0, f[0].ax, v));
        chart
            .draw_series(LineSeries::new(path, color.stroke_width(2)))
            .map_err(draw_error)?
            .label(format!("v = {v} m/s"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(draw_error)
}
