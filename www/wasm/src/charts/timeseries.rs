//! One run's time series in stacked panels, with its phases shaded.

use crate::records::Column;
use gggv::maneuver::Phase;
use plotters::coord::Shift;
use plotters::prelude::*;
use strum::EnumCount;

use super::{draw_error, extent, finite_range, padded, DrawResult, Mapping};

/// Shading of each phase code, in [`Phase`] order (settle, settle check, step test, step
/// return, wait, ramp, stopped, hold): one per phase, so a new phase needs its colour here.
const PHASE_COLORS: [RGBColor; Phase::COUNT] = [
    RGBColor(238, 238, 238),
    RGBColor(250, 225, 235),
    RGBColor(255, 236, 200),
    RGBColor(255, 245, 225),
    RGBColor(225, 240, 255),
    RGBColor(220, 245, 225),
    RGBColor(250, 215, 215),
    RGBColor(235, 225, 250),
];

/// (column index, label) of each panel, top to bottom.
const PANELS: [(Column, &str); 6] = [
    (Column::DeltaRad, "steering δ [rad]"),
    (Column::AyMps2, "a_y [m/s²]"),
    (Column::YawErrRadps, "yaw error e [rad/s]"),
    (Column::VMps, "speed v [m/s]"),
    (Column::TorqueNm, "PID torque [N·m]"),
    (Column::ExtForceXN, "F_x,ext [N]"),
];

/// The spans of constant phase: (phase code, first index, last index).
fn spans(phase: &[u8]) -> Vec<(u8, usize, usize)> {
    let mut out: Vec<(u8, usize, usize)> = Vec::new();
    for (i, &p) in phase.iter().enumerate() {
        match out.last_mut() {
            Some(last) if last.0 == p => last.2 = i,
            _ => out.push((p, i, i)),
        }
    }
    out
}

pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    flat: &[f64],
    phase: &[u8],
) -> DrawResult<Mapping> {
    root.fill(&WHITE).map_err(draw_error)?;
    let n = phase.len();
    if n == 0 || !flat.len().is_multiple_of(n) {
        return Err(format!(
            "the time series has {} values for {n} samples",
            flat.len()
        ));
    }
    let column = |c: Column| -> &[f64] {
        let i = c as usize;
        flat.get(i * n..(i + 1) * n).unwrap_or(&[])
    };
    let t = column(Column::TS);
    let t_end = t.last().copied().unwrap_or(1.0).max(1e-3);
    let spans = spans(phase);
    let panels = root.split_evenly((PANELS.len(), 1));
    let mut mapping = Mapping::default();
    for (k, (panel, &(col, label))) in panels.iter().zip(PANELS.iter()).enumerate() {
        let y = column(col);
        let (lo, hi) = extent(y.iter().copied());
        let (y0, y1) = if hi > lo {
            padded(lo, hi)
        } else {
            finite_range(lo, hi)
        };
        let last = k + 1 == PANELS.len();
        let mut chart = ChartBuilder::on(panel)
            .margin_left(8)
            .margin_right(12)
            .margin_top(4)
            .x_label_area_size(if last { 32 } else { 0 })
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, y0..y1)
            .map_err(draw_error)?;
        chart
            .draw_series(spans.iter().map(|&(p, a, b)| {
                let end = if b + 1 < t.len() { t[b + 1] } else { t[b] };
                Rectangle::new(
                    [(t[a], y0), (end, y1)],
                    PHASE_COLORS[p as usize % PHASE_COLORS.len()].filled(),
                )
            }))
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .y_desc(label)
            .x_desc(if last { "time t [s]" } else { "" })
            .y_labels(3)
            .disable_x_mesh()
            .light_line_style(RGBColor(230, 230, 230))
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(draw_error)?;
        chart
            .draw_series(LineSeries::new(
                t.iter().copied().zip(y.iter().copied()),
                RGBColor(0, 90, 160).stroke_width(1),
            ))
            .map_err(draw_error)?;
        if k == 0 {
            mapping = Mapping::of(&chart, [0.0, t_end], [y0, y1]);
        }
    }
    root.present().map_err(draw_error)?;
    Ok(mapping)
}
