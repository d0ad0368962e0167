//! The stability search's held-steering tests over time: a_y·cosβ from each hold's start, one
//! line per hold coloured by its verdict (steady, leaving, undecided), its number and held δ
//! at its end, and the limit the search found as a dashed line. Where the steady states end
//! in a fold, the steady holds flatten out below it and the leaving ones climb away: the
//! picture of why the ramp alone overshoots.

use gggv::maneuver::Verdict;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Serialize;

use super::{draw_error, draw_legend, extent, padded, Chart2d, DrawResult, HoldsOptions, Mapping};
use crate::records::{verdict_code, verdict_names, HOLD_HEADER, VERDICTS};

/// One held-steering test as the chart sees it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct HoldLine<'a> {
    /// The held steering angle [rad].
    pub delta: f64,
    pub verdict: Verdict,
    /// Time from the hold's start [s].
    pub t: &'a [f64],
    /// a_y·cosβ [m/s²].
    pub ay: &'a [f64],
}

/// The holds of `SingleRun.holds()` (see `records::holds_flat`).
pub(crate) fn parse(flat: &[f64]) -> DrawResult<Vec<HoldLine<'_>>> {
    let mut out = Vec::new();
    let mut at = 0;
    while at < flat.len() {
        let bad = || format!("the hold series is malformed at value {at}");
        let head = flat.get(at..at + HOLD_HEADER).ok_or_else(bad)?;
        let n = head[0] as usize;
        let verdict = VERDICTS.get(head[2] as usize).copied().ok_or_else(bad)?;
        let start = at + HOLD_HEADER;
        let values = flat.get(start..start + 2 * n).ok_or_else(bad)?;
        out.push(HoldLine {
            delta: head[1],
            verdict,
            t: &values[..n],
            ay: &values[n..],
        });
        at = start + 2 * n;
    }
    Ok(out)
}

/// The colour of a verdict (colour-blind-friendly: bluish green, vermilion, blue; the
/// undecided ones are also dashed).
fn verdict_color(v: Verdict) -> RGBColor {
    match v {
        Verdict::Steady => RGBColor(0, 158, 115),
        Verdict::Leaving => RGBColor(213, 94, 0),
        Verdict::Undecided => RGBColor(0, 114, 178),
    }
}

/// What the legend says of a verdict.
fn verdict_label(v: Verdict) -> &'static str {
    match v {
        Verdict::Steady => "steady: the car holds δ",
        Verdict::Leaving => "leaving: the car left its state",
        Verdict::Undecided => "undecided within the longest hold",
    }
}

/// At most about `2 × buckets` points of a line that keep its extremes: each bucket of
/// samples gives its lowest and its highest, in time order.
fn thin(t: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 2 * buckets {
        return t.iter().copied().zip(y.iter().copied()).collect();
    }
    let size = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 1);
    for start in (0..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        for i in [lo.min(hi), lo.max(hi)] {
            if out.last() != Some(&(t[i], y[i])) {
                out.push((t[i], y[i]));
            }
        }
    }
    if out.last() != Some(&(t[n - 1], y[n - 1])) {
        out.push((t[n - 1], y[n - 1]));
    }
    out
}

/// One hold as drawn (for the page and its tests).
#[derive(Debug, Serialize)]
pub(crate) struct Line {
    /// The held δ [rad].
    pub delta_rad: f64,
    /// Its verdict's name.
    pub verdict: String,
    /// Samples of its series.
    pub samples: usize,
    /// Its label.
    pub label: String,
}

/// What the chart drew: its mapping and its lines, in hold order.
#[derive(Debug, Default, Serialize)]
pub(crate) struct Drawn {
    #[serde(flatten)]
    pub mapping: Mapping,
    pub lines: Vec<Line>,
}

/// Label height [px]: labels closer than this are moved apart.
const LABEL_PX: i32 = 13;
/// Room right of the longest hold for the labels, as a share of its time.
const LABEL_ROOM: f64 = 0.28;

/// Places labels at `ends` (pixel positions of the lines' ends) so that no two of those
/// that could touch sideways (ends closer than `width` across) are closer than `LABEL_PX`
/// up and down: each label moves down past the ones above it.
fn place_labels(ends: &[(i32, i32)], width: i32) -> Vec<i32> {
    let mut order: Vec<usize> = (0..ends.len()).collect();
    order.sort_by_key(|&i| (ends[i].1, ends[i].0));
    let mut y = vec![0; ends.len()];
    let mut placed: Vec<usize> = Vec::new();
    for i in order {
        let mut yi = ends[i].1;
        // Moving down past one label can bring another into the way: repeat until clear.
        while let Some(&j) = placed
            .iter()
            .find(|&&j| (ends[j].0 - ends[i].0).abs() < width && (y[j] - yi).abs() < LABEL_PX)
        {
            yi = y[j] + LABEL_PX;
        }
        y[i] = yi;
        placed.push(i);
    }
    y
}

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    holds: &[HoldLine<'_>],
    o: &HoldsOptions,
) -> DrawResult<Drawn> {
    root.fill(&WHITE).map_err(draw_error)?;
    let (_, t1) = extent(holds.iter().flat_map(|h| h.t.iter().copied()));
    let t1 = if t1.is_finite() && t1 > 0.0 { t1 } else { 1.0 };
    let (a0, a1) = extent(
        holds
            .iter()
            .flat_map(|h| h.ay.iter().copied())
            .chain(o.limit_ay_vf_mps2),
    );
    let (y0, y1) = padded(a0, a1);
    let (x0, x1) = (0.0, t1 * (1.0 + LABEL_ROOM));
    let title = "held-steering tests of the stability search: a_y·cosβ over time";
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc("time from the hold's start [s]")
        .y_desc("a_y·cosβ [m/s²]")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(draw_error)?;
    legend_entries(&mut chart, holds, o.limit_ay_vf_mps2, (x0, x1))?;
    let names = verdict_names();
    let mut lines = Vec::with_capacity(holds.len());
    let mut ends = Vec::with_capacity(holds.len());
    for (k, h) in holds.iter().enumerate() {
        let color = verdict_color(h.verdict);
        let points = thin(h.t, h.ay, 800);
        let style = color.stroke_width(2);
        if h.verdict == Verdict::Undecided {
            chart
                .draw_series(DashedLineSeries::new(points.iter().copied(), 6, 3, style))
                .map_err(draw_error)?;
        } else {
            chart
                .draw_series(LineSeries::new(points.iter().copied(), style))
                .map_err(draw_error)?;
        }
        if let Some(&end) = points.last() {
            chart
                .draw_series(std::iter::once(Circle::new(end, 3, color.filled())))
                .map_err(draw_error)?;
            ends.push(Some(chart.backend_coord(&end)));
        } else {
            ends.push(None);
        }
        lines.push(Line {
            delta_rad: h.delta,
            verdict: names[usize::from(verdict_code(h.verdict))].clone(),
            samples: h.t.len(),
            label: format!("{}: δ = {:.6} rad", k + 1, h.delta),
        });
    }
    draw_labels(&root, holds, &ends, &lines)?;
    draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    root.present().map_err(draw_error)?;
    Ok(Drawn {
        mapping: Mapping::of(&chart, [x0, x1], [y0, y1]).titled(title),
        lines,
    })
}

/// The dashed line of the limit found, and a legend entry for each verdict the holds have,
/// in verdict order.
fn legend_entries<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart2d<'a, DB>,
    holds: &[HoldLine<'_>],
    limit: Option<f64>,
    (x0, x1): (f64, f64),
) -> DrawResult<()> {
    if let Some(limit) = limit {
        let grey = RGBColor(20, 20, 20);
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, limit), (x1, limit)],
                6,
                4,
                grey.stroke_width(1),
            ))
            .map_err(draw_error)?
            .label(format!("the limit found: a_y·cosβ = {limit:.4} m/s²"))
            .legend(move |(x, y)| {
                plotters::element::DashedPathElement::new(
                    vec![(x, y), (x + 18, y)],
                    5,
                    3,
                    grey.stroke_width(1),
                )
            });
    }
    // The legend names the verdicts the holds have, in verdict order.
    for v in VERDICTS {
        if !holds.iter().any(|h| h.verdict == v) {
            continue;
        }
        let color = verdict_color(v);
        let entry = chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(draw_error)?
            .label(verdict_label(v));
        if v == Verdict::Undecided {
            entry.legend(move |(x, y)| {
                plotters::element::DashedPathElement::new(
                    vec![(x, y), (x + 18, y)],
                    6,
                    3,
                    color.stroke_width(2),
                )
            });
        } else {
            entry.legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        }
    }
    Ok(())
}

/// The labels right of the lines' ends (`ends` in pixels, `None` for an empty hold), moved
/// apart where they would overlap, a leader line from a moved label back to its end, each on
/// a pale box so lines do not cross its text.
fn draw_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    holds: &[HoldLine<'_>],
    ends: &[Option<(i32, i32)>],
    lines: &[Line],
) -> DrawResult<()> {
    let drawn_ends: Vec<(usize, (i32, i32))> = ends
        .iter()
        .enumerate()
        .filter_map(|(k, e)| Some((k, (*e)?)))
        .collect();
    let at: Vec<(i32, i32)> = drawn_ends.iter().map(|&(_, e)| e).collect();
    let placed = place_labels(&at, 130);
    let font = ("sans-serif", 11).into_font();
    for (&(k, (x, y)), &ly) in drawn_ends.iter().zip(&placed) {
        let color = verdict_color(holds[k].verdict);
        let lx = x + 8;
        if (ly - y).abs() > 3 {
            root.draw(&PathElement::new(
                vec![(x + 2, y), (lx - 1, ly)],
                color.mix(0.4).stroke_width(1),
            ))
            .map_err(draw_error)?;
        }
        let style = font.color(&color).pos(Pos::new(HPos::Left, VPos::Center));
        let (w, h) = root
            .estimate_text_size(&lines[k].label, &style)
            .map_err(draw_error)?;
        let (w, h) = (w as i32, h as i32);
        root.draw(&Rectangle::new(
            [(lx - 2, ly - h / 2 - 1), (lx + w + 2, ly + h / 2 + 1)],
            WHITE.mix(0.85).filled(),
        ))
        .map_err(draw_error)?;
        root.draw(&Text::new(lines[k].label.clone(), (lx, ly), style))
            .map_err(draw_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Labels at the same place are moved apart; labels far apart across stay.
    #[test]
    fn labels_do_not_overlap() {
        let y = place_labels(&[(100, 50), (100, 50), (105, 55), (400, 50)], 130);
        assert_eq!(y[0], 50);
        assert_eq!(y[1], 50 + LABEL_PX);
        assert_eq!(y[2], 50 + 2 * LABEL_PX);
        assert_eq!(y[3], 50, "far across: not in the way");
    }

    /// Thinning keeps a line's extremes and its last point.
    #[test]
    fn thinning_keeps_the_extremes() {
        let t: Vec<f64> = (0..10_000).map(|i| f64::from(i) * 1e-3).collect();
        let mut y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        y[4321] = 5.0;
        let p = thin(&t, &y, 100);
        assert!(p.len() <= 202, "{}", p.len());
        assert!(p.contains(&(t[4321], 5.0)));
        assert_eq!(p.last(), Some(&(t[9999], y[9999])));
        assert!(p.windows(2).all(|w| w[1].0 > w[0].0));
    }
}
