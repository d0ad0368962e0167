//! Helpers shared by the integration tests.

use gggv::maneuver::RunResult;
use gggv::model::ValidationParams;

/// Error statistics of a validation sweep against the analytic circle.
#[derive(Debug, Default)]
pub struct CircleErrors {
    /// Feasible points compared.
    pub feasible: usize,
    /// Points whose feasible/infeasible classification disagrees with the circle.
    pub misclassified: Vec<(f64, f64)>,
    /// Mean |a_y − √((μ a_max)² − (a_x + d)²)| over the feasible points [m/s²].
    pub mean_abs: f64,
    /// Largest such error and the a_x where it occurs.
    pub max_abs: (f64, f64),
}

/// Compares every run with the analytic circle of `params` at the run's friction scale μ.
pub fn circle_errors(runs: &[RunResult], params: &ValidationParams) -> CircleErrors {
    let mut e = CircleErrors::default();
    let mut sum = 0.0;
    for r in runs {
        let ax = r.target.ax_mps2;
        match (params.analytic_ay_max_mu(ax, r.target.mu), r.ay_corr_mps2) {
            (Some(exact), Some(got)) if r.status.is_feasible() => {
                let err = (got - exact).abs();
                sum += err;
                e.feasible += 1;
                if err > e.max_abs.0 {
                    e.max_abs = (err, ax);
                }
            }
            (None, None) if !r.status.is_feasible() => {}
            _ => e.misclassified.push((r.target.v_mps, ax)),
        }
    }
    e.mean_abs = sum / e.feasible.max(1) as f64;
    e
}
