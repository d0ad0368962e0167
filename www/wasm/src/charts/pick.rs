//! Which run a mouse position on a chart points at: the nearest of the runs the chart draws
//! (the same slice as its drawing), within a small distance in plot fractions.

use wasm_bindgen::prelude::*;

use super::{parse, run_point, same, GgOptions, KappaOptions, Mapping, RunPoint};
use crate::records::RECORD_STRIDE;

/// Largest squared distance, in fractions of the plot's width and height, at which a point
/// is hit.
const HIT: f64 = 0.003;

impl Mapping {
    /// The data coordinates at canvas pixel (`px`, `py`), `None` outside the plot area.
    fn data_at(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        let fx = (px - f64::from(self.left)) / f64::from(self.right - self.left);
        let fy = (py - f64::from(self.top)) / f64::from(self.bottom - self.top);
        ((0.0..=1.0).contains(&fx) && (0.0..=1.0).contains(&fy)).then(|| {
            (
                self.x[0] + fx * (self.x[1] - self.x[0]),
                self.y[1] - fy * (self.y[1] - self.y[0]),
            )
        })
    }
}

/// The finished runs of `records` with their run index.
fn runs(records: &[f64]) -> impl Iterator<Item = (usize, RunPoint)> + '_ {
    records
        .chunks_exact(RECORD_STRIDE)
        .enumerate()
        .filter_map(|(i, r)| Some((i, run_point(r)?)))
}

/// The index of the candidate (index, x, y) nearest to `at` on the plot of `m`, if it is
/// within [`HIT`].
fn nearest(
    candidates: impl Iterator<Item = (usize, f64, f64)>,
    m: &Mapping,
    at: (f64, f64),
) -> Option<u32> {
    let (sx, sy) = (m.x[1] - m.x[0], m.y[1] - m.y[0]);
    let mut best = None;
    let mut best_d = f64::INFINITY;
    for (i, x, y) in candidates {
        let (dx, dy) = ((x - at.0) / sx, (y - at.1) / sy);
        let d = dx * dx + dy * dy;
        if d < best_d {
            best_d = d;
            best = Some(i);
        }
    }
    best.filter(|_| best_d < HIT)
        .and_then(|i| u32::try_from(i).ok())
}

/// The run under canvas pixel (`px`, `py`) of the g-g slice drawn with `options` and
/// `mapping` (JSON, as `drawGg` took and returned them): its index among `records`, or
/// nothing. Feasible runs are hit on the side of the mouse, the others at a_y = 0.
#[wasm_bindgen(js_name = pickGg)]
pub fn pick_gg(
    records: &[f64],
    options: &str,
    mapping: &str,
    px: f64,
    py: f64,
) -> Result<Option<u32>, JsError> {
    let o: GgOptions = parse(options, "g-g")?;
    let m: Mapping = parse(mapping, "g-g mapping")?;
    let Some(at) = m.data_at(px, py) else {
        return Ok(None);
    };
    let side = if at.0 < 0.0 { -1.0 } else { 1.0 };
    let shown = runs(records).filter(|(_, r)| {
        same(r.gz, o.gz)
            && o.mus.iter().any(|&mu| same(r.mu, mu))
            && o.speeds.iter().any(|&v| same(r.v, v))
    });
    let points = shown.map(|(i, r)| (i, if r.ay.is_finite() { side * r.ay } else { 0.0 }, r.ax));
    Ok(nearest(points, &m, at))
}

/// The run under canvas pixel (`px`, `py`) of the κ chart drawn with `options` and `mapping`
/// (JSON, as `drawKappa` took and returned them): its index among `records`, or nothing.
#[wasm_bindgen(js_name = pickKappa)]
pub fn pick_kappa(
    records: &[f64],
    options: &str,
    mapping: &str,
    px: f64,
    py: f64,
) -> Result<Option<u32>, JsError> {
    let o: KappaOptions = parse(options, "κ")?;
    let m: Mapping = parse(mapping, "κ mapping")?;
    let Some(at) = m.data_at(px, py) else {
        return Ok(None);
    };
    let shown = runs(records).filter(|(_, r)| r.in_slice(o.gz, o.mu) && r.kappa.is_finite());
    Ok(nearest(shown.map(|(i, r)| (i, r.ax, r.kappa)), &m, at))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::{push, status_of, Field};
    use gggv::maneuver::{RunResult, Status, StopReason, Target};

    fn record(v: f64, ax: f64, status: Status, ay: Option<f64>) -> Vec<f64> {
        let r = RunResult {
            target: Target {
                gz_mps2: 9.81,
                mu: 1.0,
                v_mps: v,
                ax_mps2: ax,
            },
            status,
            stop_reason: StopReason::PeakFound,
            ay_corr_mps2: ay,
            ay_body_mps2: ay,
            ay_vf_mps2: ay,
            beta_rad: None,
            kappa_mps2_per_rad: Some(100.0 + ax),
            delta_rate_radps: None,
            steps: 10,
            simulated_s: 1.0,
            adaptive: false,
            limit: None,
            stop: None,
        };
        let mut out = Vec::new();
        push(&mut out, &r);
        assert_eq!(status_of(Field::Status.in_record(&out)), Some(status));
        out
    }

    /// A plot of 100 × 100 pixels from (0, 0) over a_y −20…20, a_x −20…20.
    const MAPPING: &str =
        r#"{"left": 0, "top": 0, "right": 100, "bottom": 100, "x": [-20, 20], "y": [-20, 20]}"#;

    /// The pixel of data point (x, y) on [`MAPPING`].
    fn px(x: f64, y: f64) -> (f64, f64) {
        ((x + 20.0) * 2.5, (20.0 - y) * 2.5)
    }

    #[test]
    fn the_gg_slice_hits_the_run_drawn_nearest_the_mouse() {
        let records: Vec<f64> = [
            record(30.0, 0.0, Status::Understeer, Some(19.9)),
            record(40.0, 0.0, Status::Understeer, Some(15.0)),
            record(30.0, -15.0, Status::Infeasible, None),
            vec![f64::NAN; RECORD_STRIDE],
        ]
        .concat();
        let options = r#"{"gz": 9.81, "speeds": [30], "mus": [1], "circle": null}"#;
        let pick = |x, y| {
            let (a, b) = px(x, y);
            pick_gg(&records, options, MAPPING, a, b).unwrap()
        };
        // Mirrored: either side of the envelope.
        assert_eq!(pick(19.8, 0.1), Some(0));
        assert_eq!(pick(-19.8, 0.1), Some(0));
        // v = 40 is not drawn; the infeasible run sits at a_y = 0.
        assert_eq!(pick(15.0, 0.0), None);
        assert_eq!(pick(0.2, -15.0), Some(2));
        // Outside the plot, nothing.
        assert_eq!(
            pick_gg(&records, options, MAPPING, 101.0, 50.0).unwrap(),
            None
        );
        let all = r#"{"gz": 9.81, "speeds": [30, 40], "mus": [1], "circle": null}"#;
        let (a, b) = px(15.0, 0.0);
        assert_eq!(pick_gg(&records, all, MAPPING, a, b).unwrap(), Some(1));
    }

    #[test]
    fn the_kappa_chart_hits_runs_by_a_x_and_kappa() {
        let records: Vec<f64> = [
            record(30.0, 0.0, Status::Understeer, Some(19.9)),
            record(30.0, 10.0, Status::Understeer, Some(12.0)),
        ]
        .concat();
        let mapping =
            r#"{"left": 0, "top": 0, "right": 100, "bottom": 100, "x": [-20, 20], "y": [90, 130]}"#;
        let options = r#"{"gz": 9.81, "highlight": null}"#;
        // κ = 110 at a_x = 10: pixel (75, 50).
        assert_eq!(
            pick_kappa(&records, options, mapping, 75.0, 50.0).unwrap(),
            Some(1)
        );
        assert_eq!(
            pick_kappa(&records, options, mapping, 50.0, 75.0).unwrap(),
            Some(0)
        );
        assert_eq!(
            pick_kappa(&records, options, mapping, 20.0, 10.0).unwrap(),
            None
        );
    }
}
