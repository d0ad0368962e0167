//! Steering actuator PT1 (spec §2): one state δ, rate- and angle-limited first-order lag.

use super::math::{clamp, max, min};
use super::params::schema::ocd_params;

ocd_params! {
    /// Parameters of the PT1 steering actuator (spec §2, §7.1; prefix `steering_actuator.`).
    pub struct SteeringParams {
        /// Time constant T [s].
        t_pt1_s: f64 = "T_PT1", Positive;
        /// Angle limit δ_max [rad]; the derivative is gated once |δ| reaches it.
        angle_max_rad: f64 = "angle_max_rad", Positive;
        /// Rate limit δ̇_max [rad/s].
        angle_rate_max_radps: f64 = "angle_rate_max_radps", Positive;
        /// Constant offset added to the front road-wheel angles [rad].
        static_offset_rad: f64 = "static_offset_rad", Finite;
    }
}

/// The PT1 actuator with its parameters resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pt1Steering {
    t_s: f64,
    angle_max_rad: f64,
    rate_max_radps: f64,
    offset_rad: f64,
}

impl Pt1Steering {
    /// Resolves the parameters (already validated).
    pub fn new(p: &SteeringParams) -> Self {
        Self {
            t_s: p.t_pt1_s,
            angle_max_rad: p.angle_max_rad,
            rate_max_radps: p.angle_rate_max_radps,
            offset_rad: p.static_offset_rad,
        }
    }

    /// δ̇ for the state `delta` and the (unclamped) request `request`.
    #[inline(always)]
    pub fn derivative(&self, delta: f64, request: f64) -> f64 {
        let rate = clamp(
            (request - delta) / self.t_s,
            -self.rate_max_radps,
            self.rate_max_radps,
        );
        if delta <= -self.angle_max_rad {
            max(0.0, rate)
        } else if delta >= self.angle_max_rad {
            min(0.0, rate)
        } else {
            rate
        }
    }

    /// Front road-wheel angle δ + δ_off (FL = FR; the rear wheels are not steered).
    #[inline(always)]
    pub fn front_wheel_angle(&self, delta: f64) -> f64 {
        delta + self.offset_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn actuator() -> Pt1Steering {
        Pt1Steering::new(&SteeringParams {
            t_pt1_s: 0.06,
            angle_max_rad: 0.3,
            angle_rate_max_radps: 0.5,
            static_offset_rad: 0.01,
        })
    }

    #[test]
    fn rate_limit_and_gating() {
        let s = actuator();
        assert_eq!(s.derivative(0.0, 0.05), 0.5);
        assert_eq!(s.derivative(0.0, 0.01), 0.01 / 0.06);
        assert_eq!(s.derivative(0.3, 1.0), 0.0);
        assert_eq!(s.derivative(0.3, 0.0), -0.5);
        assert_eq!(s.derivative(-0.31, -1.0), 0.0);
        assert_eq!(s.front_wheel_angle(0.1), 0.1 + 0.01);
    }
}
