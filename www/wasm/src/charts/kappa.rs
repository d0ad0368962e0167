//! The lateral-acceleration gain inspector: κ over a_x, one line per speed (paper Fig. 6); a
//! pinned result A dashed in the same colours.

use crate::records::Field;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    by_x, compare_legend, draw_error, draw_legend, extent, mu_label, padded, parse_records,
    series_color, DrawResult, KappaOptions, Mapping, RunPoint,
};

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    records: &[f64],
    pinned: &[f64],
    o: &KappaOptions,
) -> DrawResult<Mapping> {
    root.fill(&WHITE).map_err(draw_error)?;
    let runs = parse_records(records);
    let runs_a = parse_records(pinned);
    let in_slice = |r: &&RunPoint| r.in_slice(o.gz, o.mu) && r.kappa.is_finite();
    let slice: Vec<_> = runs.iter().filter(in_slice).collect();
    let slice_a: Vec<_> = runs_a.iter().filter(in_slice).collect();
    let both = || slice.iter().chain(slice_a.iter());
    let (ax0, ax1) = extent(both().map(|r| r.ax));
    let (k0, k1) = extent(both().map(|r| r.kappa));
    let (x0, x1) = padded(ax0, ax1);
    let (y0, y1) = padded(k0.min(0.0), k1);
    let mut title = format!(
        "lateral acceleration gain κ at g̃ = {} m/s²{}",
        o.gz,
        mu_label(o.mu)
    );
    if !pinned.is_empty() {
        title.push_str(": A dashed, B solid");
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(&title, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc("longitudinal acceleration a_x [m/s²]")
        .y_desc("κ = Δa_y / Δδ [m/s² per rad]")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(draw_error)?;
    let mut speeds: Vec<f64> = both().map(|r| r.v).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    for (i, &v) in speeds.iter().enumerate() {
        let color = series_color(i);
        let mut pts_a: Vec<(f64, f64)> = slice_a
            .iter()
            .filter(|r| r.v == v)
            .map(|r| (r.ax, r.kappa))
            .collect();
        pts_a.sort_by(by_x);
        chart
            .draw_series(DashedLineSeries::new(pts_a, 7, 5, color.stroke_width(2)))
            .map_err(draw_error)?;
        let mut pts: Vec<(f64, f64)> = slice
            .iter()
            .filter(|r| r.v == v)
            .map(|r| (r.ax, r.kappa))
            .collect();
        pts.sort_by(by_x);
        chart
            .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
            .map_err(draw_error)?
            .label(format!("v = {v} m/s"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        chart
            .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))
            .map_err(draw_error)?;
    }
    if let Some(i) = o.highlight {
        if let Some(r) = records.chunks_exact(crate::RECORD_STRIDE).nth(i) {
            let (ax, kappa) = (
                Field::AxMps2.in_record(r),
                Field::KappaMps2PerRad.in_record(r),
            );
            if kappa.is_finite() {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (ax, kappa),
                        7,
                        BLACK.stroke_width(2),
                    )))
                    .map_err(draw_error)?;
            }
        }
    }
    if !pinned.is_empty() {
        compare_legend(&mut chart)?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(draw_error)?;
    Ok(Mapping::of(&chart, [x0, x1], [y0, y1]).titled(title))
}
