//! The comparison's difference view: a_y,max(B) − a_y,max(A) over a_x, one line per speed, at
//! the (g̃, μ, v, a_x) points both results have and where both are feasible.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use super::{
    draw_error, draw_legend, extent, mu_label, padded, same, series_color, DiffOptions, DrawResult,
    Mapping, RunPoint,
};
use crate::words::fixed;

/// What the difference view drew: its mapping, every difference, and the points that are
/// feasible in only one of the results.
#[derive(Debug, Default, Serialize)]
pub(crate) struct Drawn {
    #[serde(flatten)]
    pub mapping: Mapping,
    /// (v, a_x, a_y,max(B) − a_y,max(A)) of each shared point feasible in both [m/s, m/s²,
    /// m/s²], by speed, then a_x.
    pub differences: Vec<[f64; 3]>,
    /// Shared points feasible in B only, and in A only.
    pub only_b: usize,
    pub only_a: usize,
    /// The caption in words: how many points differ, by how much, and those feasible in
    /// one result only.
    pub summary: String,
}

impl Drawn {
    fn summary(&self) -> String {
        let d = &self.differences;
        if d.is_empty() {
            return "A and B have no feasible (g̃, μ, v, a_x) point in common yet.".to_string();
        }
        let (lo, hi) = extent(d.iter().map(|p| p[2]));
        let only = if self.only_b > 0 || self.only_a > 0 {
            format!(
                " · feasible in B only: {}, in A only: {}",
                self.only_b, self.only_a
            )
        } else {
            String::new()
        };
        format!(
            "{} a_x points feasible in both; Δa_y,max from {} to {} m/s²{only}",
            d.len(),
            fixed(lo, 4),
            fixed(hi, 4)
        )
    }
}

/// The differences of `b` against `a` in the slice of `o`.
pub(crate) fn differences(b: &[RunPoint], a: &[RunPoint], o: &DiffOptions) -> Drawn {
    let mut out = Drawn::default();
    for rb in b.iter().filter(|r| r.in_slice(o.gz, o.mu)) {
        let Some(ra) = a.iter().find(|ra| {
            same(ra.gz, rb.gz) && same(ra.mu, rb.mu) && same(ra.v, rb.v) && same(ra.ax, rb.ax)
        }) else {
            continue;
        };
        match (rb.feasible(), ra.feasible()) {
            (true, true) => out.differences.push([rb.v, rb.ax, rb.ay - ra.ay]),
            (true, false) => out.only_b += 1,
            (false, true) => out.only_a += 1,
            (false, false) => {}
        }
    }
    out.differences
        .sort_by(|p, q| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])));
    out.summary = out.summary();
    out
}

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    b: &[RunPoint],
    a: &[RunPoint],
    o: &DiffOptions,
) -> DrawResult<Drawn> {
    root.fill(&WHITE).map_err(draw_error)?;
    let mut drawn = differences(b, a, o);
    let d = &drawn.differences;
    let (ax0, ax1) = extent(d.iter().map(|p| p[1]));
    let (d0, d1) = extent(d.iter().map(|p| p[2]));
    let (x0, x1) = padded(ax0, ax1);
    // Zero always in view, and a span of at least 0.02 m/s² so noise is not blown up.
    let (lo, hi) = (d0.min(0.0), d1.max(0.0));
    let (lo, hi) = if hi - lo < 0.02 {
        let mid = 0.5 * (lo + hi);
        (mid - 0.01, mid + 0.01)
    } else {
        (lo, hi)
    };
    let (y0, y1) = padded(lo, hi);
    let title = format!(
        "a_y,max(B) − a_y,max(A) at g̃ = {} m/s²{}",
        o.gz,
        mu_label(o.mu)
    );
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
        .y_desc("Δa_y,max = B − A [m/s²]")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(draw_error)?;
    chart
        .draw_series(LineSeries::new(
            [(x0, 0.0), (x1, 0.0)],
            RGBColor(90, 90, 90).stroke_width(1),
        ))
        .map_err(draw_error)?;
    // Colours by the speed's place among B's speeds, as in the g-g slice's overlay.
    for (i, &v) in o.speeds.iter().enumerate() {
        let color = series_color(i);
        let pts: Vec<(f64, f64)> = d
            .iter()
            .filter(|p| same(p[0], v))
            .map(|p| (p[1], p[2]))
            .collect();
        if pts.is_empty() {
            continue;
        }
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
    if !d.is_empty() {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present().map_err(draw_error)?;
    drawn.mapping = Mapping::of(&chart, [x0, x1], [y0, y1]).titled(title);
    Ok(drawn)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gggv::maneuver::Status;

    fn run(v: f64, ax: f64, status: Status, ay: f64) -> RunPoint {
        RunPoint {
            gz: 9.81,
            mu: 1.0,
            v,
            ax,
            status,
            ay,
            kappa: f64::NAN,
        }
    }

    #[test]
    fn differences_are_taken_at_shared_points_feasible_in_both() {
        let a = [
            run(30.0, 0.0, Status::Understeer, 10.0),
            run(30.0, 5.0, Status::Infeasible, f64::NAN),
            run(30.0, -5.0, Status::Understeer, 9.0),
        ];
        let b = [
            run(30.0, 0.0, Status::Understeer, 10.5),
            run(30.0, 5.0, Status::Oversteer, 3.0),
            run(30.0, -5.0, Status::Understeer, 8.75),
            run(40.0, 0.0, Status::Understeer, 11.0), // not in A
        ];
        let o = DiffOptions {
            gz: 9.81,
            mu: None,
            speeds: vec![30.0, 40.0],
        };
        let d = differences(&b, &a, &o);
        assert_eq!(d.differences, vec![[30.0, -5.0, -0.25], [30.0, 0.0, 0.5]]);
        assert_eq!((d.only_b, d.only_a), (1, 0));
        assert_eq!(
            d.summary,
            "2 a_x points feasible in both; Δa_y,max from -0.2500 to 0.5000 m/s² · feasible in B \
             only: 1, in A only: 0"
        );
        let none = differences(&b[3..], &a, &o);
        assert!(none.summary.starts_with("A and B have no feasible"));
    }
}
