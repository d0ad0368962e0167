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
    /// The car left calm under the step (v or a_x out of the gain test's tolerances).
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

    /// How far a_y cosβ has moved from where the test began [m/s²].
    pub fn response(&self, o: &Signals) -> f64 {
        (o.ay_vf - self.ay_at_start).abs()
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
        // gives it as it is; one that still grows faster and faster (straight running
        // unstable, or a step past the fold) did not hold the step.
        if k >= n.read + n.hold_max {
            if s.gain_test.steady_ay_rate_mps3 > 0.0 && self.accelerates() {
                return GainStep::Diverges;
            }
            return GainStep::Measured(kappa);
        }
        GainStep::Steer(self.step * ((k + 1).min(n.rise) as f64 / n.rise as f64))
    }

    /// a_y cosβ's last two block changes have the same sign and the later one is larger: the
    /// response moves away faster and faster.
    fn accelerates(&self) -> bool {
        let (d1, d2) = self.ay.changes();
        self.ay.ready() && d1 * d2 > 0.0 && d2.abs() > d1.abs()
    }

    /// The response is steady: a_y cosβ's rate over the moving-mean window below
    /// `gain_test.steady_ay_rate_mps3`, and over each of the last two whole windows too, β's
    /// below `gain_test.steady_beta_rate_radps` over both, and the yaw error (against the
    /// kinematic steady yaw rate) below `search.clean_peak_yaw_err_radps`. The rates scale
    /// with the step against `gain_test.delta_rad` (the response is linear in it): a retried
    /// step of a tenth asks the same relative steadiness of κ, where the absolute rates would
    /// call a response of 0.03 m/s² that doubles every second steady.
    fn steady(&self, o: &Signals, s: &ManeuverSettings, window_s: f64) -> bool {
        let scale = (self.step / s.gain_test.delta_rad).min(1.0);
        let ay_rate = s.gain_test.steady_ay_rate_mps3 * scale;
        let ay_tol = ay_rate * window_s;
        let beta_tol = s.gain_test.steady_beta_rate_radps * scale * window_s;
        let (a1, a2) = self.ay.changes();
        let (b1, b2) = self.beta.changes();
        o.ay_rate.abs() < ay_rate
            && self.ay.ready()
            && a1.abs() < ay_tol
            && a2.abs() < ay_tol
            && b1.abs() < beta_tol
            && b2.abs() < beta_tol
            && o.yaw_err_kin < s.search.clean_peak_yaw_err_radps
    }
}
