//! Detached stable branches: steady states with more grip than a fold's limit that the car
//! reaches only when steered there quickly.
//!
//! On some cars, past the fold of the branch that grows from straight running, a second
//! steady branch exists: e.g. under heavy braking the car spins off the first branch just past
//! its fold, but a steering angle several times larger, raised in 4 s from straight running,
//! settles on an understeering branch (front slip angles beyond the tire's peak) whose
//! a_y cosβ is higher than the first branch's limit. The limit stays that of the branch
//! connected to straight running (reachable by steering slowly, which is what a planner
//! assumes); the detached branch is reported beside it. The scan holds [`SCAN`] times the
//! largest steady δ of the search's bracket ([`scan_deltas`]) and keeps the steady holds more
//! than [`AY_SHARE`] above the limit ([`branch_of`]). `gggv verify --detached` and the run
//! itself (`search.detached_scan`, `gggv run --detached`, the page's single-run inspector)
//! make the same scan.

use serde::{Deserialize, Serialize};

use super::{Held, HeldSpec, LimitDetail, LimitMethod};

/// The holds that look for a detached stable branch, in multiples of the largest steady δ.
pub const SCAN: [f64; 3] = [2.0, 5.0, 10.0];

/// A steady hold of the scan counts as a detached branch when its a_y cosβ lies more than
/// this share above the limit's (the tolerance `gggv verify` allows a held check).
pub const AY_SHARE: f64 = 0.01;

/// A stable branch above the limit that the car reaches only when steered quickly.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DetachedBranch {
    /// The smallest and the largest of the scan's δ that held it [rad].
    pub delta_rad: [f64; 2],
    /// Its largest steady a_y cosβ [m/s²].
    pub ay_vf_mps2: f64,
    /// The mean front and rear slip angles in that state [rad], where the model reports
    /// them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_rad: Option<[f64; 2]>,
}

/// How the scan's holds are made: δ raised in 4 s from straight running (not at the ramp's
/// rate: steering slowly there leaves the branch at its fold), held 60 s, judged over the
/// last 15 s ([`HeldSpec::default`]).
pub fn spec() -> HeldSpec {
    HeldSpec::default()
}

/// The δ the scan holds for a limit of the stability search with a steady hold, else none.
pub fn scan_deltas(limit: &LimitDetail) -> Option<[f64; 3]> {
    match (limit.method, limit.bracket_rad) {
        (LimitMethod::StabilitySearch, Some([Some(lo), _])) if lo > 0.0 => {
            Some(SCAN.map(|k| k * lo))
        }
        _ => None,
    }
}

/// The detached branch among the scan's `holds`, given the limit's a_y cosβ `reported`: the
/// steady holds more than [`AY_SHARE`] above it, with the slip angles of the one of most
/// grip; none when no hold is.
pub fn branch_of(reported: f64, holds: &[Held]) -> Option<DetachedBranch> {
    let mut found: Option<DetachedBranch> = None;
    for h in holds
        .iter()
        .filter(|h| h.steady && h.ay_vf_mps2 > (1.0 + AY_SHARE) * reported)
    {
        let d = found.get_or_insert(DetachedBranch {
            delta_rad: [h.delta_rad; 2],
            ay_vf_mps2: h.ay_vf_mps2,
            alpha_rad: h.alpha_rad,
        });
        d.delta_rad = [
            d.delta_rad[0].min(h.delta_rad),
            d.delta_rad[1].max(h.delta_rad),
        ];
        if h.ay_vf_mps2 > d.ay_vf_mps2 {
            d.ay_vf_mps2 = h.ay_vf_mps2;
            d.alpha_rad = h.alpha_rad;
        }
    }
    found
}

/// The branch in words, for `gggv run` and `gggv verify`: "a_y cosβ = 23.98 m/s² held at
/// δ = 0.0249 … 0.0623 rad, raised in 4 s from straight running (front/rear slip angles
/// −0.121 / −0.043 rad)".
pub fn words(d: &DetachedBranch) -> String {
    let [lo, hi] = d.delta_rad;
    let at = if lo == hi {
        format!("δ = {lo:.4} rad")
    } else {
        format!("δ = {lo:.4} … {hi:.4} rad")
    };
    let alpha = d.alpha_rad.map_or(String::new(), |[f, r]| {
        format!(" (front/rear slip angles {f:.3} / {r:.3} rad)")
    });
    format!(
        "a_y cosβ = {:.2} m/s² held at {at}, raised in 4 s from straight running{alpha}",
        d.ay_vf_mps2
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn held(delta_rad: f64, steady: bool, ay: f64) -> Held {
        Held {
            delta_rad,
            settled: true,
            steady,
            ay_vf_mps2: ay,
            ay_corr_mps2: ay,
            beta_rad: 0.0,
            ay_range_mps2: 0.0,
            beta_range_rad: 0.0,
            yaw_err_radps: 0.0,
            wheel_growth: 1.0,
            steps: 1,
            stop: None,
            stop_after_raise_s: None,
            stop_wheels: [false; 4],
            peak_ay_vf_mps2: Some(ay),
            raise_s: 4.0,
            alpha_rad: Some([-2.0 * delta_rad, -0.01]),
        }
    }

    #[test]
    fn only_steady_holds_well_above_the_limit_are_a_detached_branch() {
        // Within 1 % of the limit, or not steady: no branch.
        assert_eq!(branch_of(10.0, &[held(0.02, true, 10.09)]), None);
        assert_eq!(branch_of(10.0, &[held(0.02, false, 30.0)]), None);
        let d = branch_of(
            10.0,
            &[
                held(0.02, true, 12.0),
                held(0.05, true, 14.0),
                held(0.1, false, 2.0),
            ],
        )
        .unwrap();
        assert_eq!(d.delta_rad, [0.02, 0.05]);
        assert_eq!(d.ay_vf_mps2, 14.0);
        assert_eq!(d.alpha_rad, Some([-0.1, -0.01]));
        assert!(
            words(&d).contains("δ = 0.0200 … 0.0500 rad"),
            "{}",
            words(&d)
        );
    }
}
