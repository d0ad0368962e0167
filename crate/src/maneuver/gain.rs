//! The gain test: a small steering step Δδ, held until the lateral response is steady;
//! κ = Δa_y / Δδ sets the ramp rate (paper eq. 2).

use super::phases::{Counts, Signals};
use super::steady::Trend;
use super::{ManeuverSettings, Scoring};

/// The gain test of one step size.
#[derive(Clone, Debug)]
pub(super) struct GainTest {
    start: u64,
    ay_at_start: f64,
    beta_at_start: f64,
    /// The step Δδ [rad].
    step: f64,
    ay: Trend,
    beta: Trend,
}

/// What the gain test asks of the run.
pub(super) enum GainStep {
    /// Steer this δ and go on.
    Steer(f64),
    /// The car is no longer calm: back to settling.
    Restart,
    /// κ [m/s² per rad] was read on a steady (or, after the longest wait, a converging)
    /// response.
    Measured(f64),
    /// The car spun off: it does not hold even this step.
    Diverges,
}

impl GainTest {
    /// A test of step `step` [rad] from sample `o`.
    pub fn new(o: Signals, n_mean: u64, step: f64) -> Self {
        Self {
            start: o.i,
            ay_at_start: o.ay_vf,
            beta_at_start: libm::atan(o.q),
            step,
            ay: Trend::new(n_mean),
            beta: Trend::new(n_mean),
        }
    }

    /// The step size of this test [rad].
    pub fn step(&self) -> f64 {
        self.step
    }

    pub fn sample(&mut self, o: Signals, s: &ManeuverSettings, n: &Counts) -> GainStep {
        if !o.calm {
            return GainStep::Restart;
        }
        let k = o.i - self.start;
        let beta = libm::atan(o.q);
        self.ay.push(o.ay_vf);
        self.beta.push(beta);
        let far = o.yaw_err_kin > s.stop.yaw_err_max_radps
            || (beta - self.beta_at_start).abs() > s.search.leave_beta_rad;
        // The car spun off (β or the yaw error moved far): it does not hold this step. A
        // response that only keeps growing may still settle in a turn (under hard braking
        // straight running can be unstable while turns are not); it is waited for.
        if s.gain_test.steady_ay_rate_mps3 > 0.0 && far {
            return GainStep::Diverges;
        }
        let steady = s.gain_test.steady_ay_rate_mps3 <= 0.0 || self.steady(&o, s, n.window_s);
        // gggv: the change of a_y over the step; the reference: a_y itself.
        let base = match s.ramp.scoring {
            Scoring::LastStable => self.ay_at_start,
            Scoring::Reference => 0.0,
        };
        let kappa = (o.ay_vf - base) / self.step;
        if k >= n.read && steady {
            return GainStep::Measured(kappa);
        }
        // κ only sets the ramp rate: after the longest wait a response that still converges
        // (it did not run away) gives it as it is.
        if k >= n.read + n.hold_max {
            return GainStep::Measured(kappa);
        }
        GainStep::Steer(self.step * ((k + 1).min(n.rise) as f64 / n.rise as f64))
    }

    /// The response is steady: a_y cosβ's rate over the moving-mean window below
    /// `gain_test.steady_ay_rate_mps3`, and over each of the last two whole windows too, β's
    /// below `gain_test.steady_beta_rate_radps` over both, and the yaw error (against the
    /// kinematic steady yaw rate) below `search.clean_peak_yaw_err_radps`.
    fn steady(&self, o: &Signals, s: &ManeuverSettings, window_s: f64) -> bool {
        let ay_tol = s.gain_test.steady_ay_rate_mps3 * window_s;
        let beta_tol = s.gain_test.steady_beta_rate_radps * window_s;
        let (a1, a2) = self.ay.changes();
        let (b1, b2) = self.beta.changes();
        o.ay_rate.abs() < s.gain_test.steady_ay_rate_mps3
            && self.ay.ready()
            && a1.abs() < ay_tol
            && a2.abs() < ay_tol
            && b1.abs() < beta_tol
            && b2.abs() < beta_tol
            && o.yaw_err_kin < s.search.clean_peak_yaw_err_radps
    }
}
