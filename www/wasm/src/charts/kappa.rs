//! The lateral-acceleration gain inspector: κ over a_x, one line per speed (paper Fig. 6).

use crate::records::Field;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    draw_error, draw_legend, extent, mu_label, padded, parse_records, series_color, DrawResult,
    KappaOptions, Mapping,
};

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    records: &[f64],
    o: &KappaOptions,
) -> DrawResult<Mapping> {
    root.fill(&WHITE).map_err(draw_error)?;
    let runs = parse_records(records);
    let slice: Vec<_> = runs
        .iter()
        .filter(|r| r.in_slice(o.gz, o.mu) && r.kappa.is_finite())
        .collect();
    let (ax0, ax1) = extent(slice.iter().map(|r| r.ax));
    let (k0, k1) = extent(slice.iter().map(|r| r.kappa));
    let (x0, x1) = padded(ax0, ax1);
    let (y0, y1) = padded(k0.min(0.0), k1);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "lateral acceleration gain κ at g̃ = {} m/s²{}",
                o.gz,
                mu_label(o.mu)
            ),
            ("sans-serif", 17),
        )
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
    let mut speeds: Vec<f64> = slice.iter().map(|r| r.v).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    for (i, &v) in speeds.iter().enumerate() {
        let color = series_color(i);
        let mut pts: Vec<(f64, f64)> = slice
            .iter()
            .filter(|r| r.v == v)
            .map(|r| (r.ax, r.kappa))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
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
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(draw_error)?;
    Ok(Mapping::of(&chart, [x0, x1], [y0, y1]))
}
