//! The force-constrained validation model of the paper (§IV-B; `qss-procedure.md` §4).
//!
//! A point mass with a kinematic steering relation whose combined force is clamped to a
//! circle of radius F_max = a_max·m. With a drag of D = d·m it has the analytic g-g envelope
//! a_y,max = √(a_max² − (a_x + d)²) for −a_max − d ≤ a_x ≤ a_max − d, independent of v and g̃.
//!
//! Only the speed v is integrated: x, y and ψ feed no output.

use nalgebra::Vector1;
use serde::{Deserialize, Serialize};

use super::{InitialState, Inputs, Outputs, VehicleModel};
use crate::error::{self, Result};
use crate::integrate::dormand_prince_step;

/// Parameters of [`PointMassValidation`]. Defaults are the paper's reference values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ValidationParams {
    /// Total mass m [kg].
    pub mass_kg: f64,
    /// CoG to front axle l_f [m]; only the wheelbase l_f + l_r enters the steering relation.
    pub lf_m: f64,
    /// CoG to rear axle l_r [m].
    pub lr_m: f64,
    /// Rolling radius r [m], front and rear: F_x,req = ΣT / r.
    pub wheel_radius_m: f64,
    /// Radius of the force circle as an acceleration, a_max = F_max / m [m/s²].
    pub a_max_mps2: f64,
    /// Drag as a deceleration d = D / m [m/s²]; shifts the circle down by d.
    pub drag_mps2: f64,
}

impl Default for ValidationParams {
    fn default() -> Self {
        Self {
            mass_kg: 782.0,
            lf_m: 1.5,
            lr_m: 1.5,
            wheel_radius_m: 0.3,
            a_max_mps2: 20.0,
            drag_mps2: 2.0,
        }
    }
}

impl ValidationParams {
    /// Checks every field; the error names the field, its value and what is allowed.
    pub fn validate(&self) -> Result<()> {
        error::positive("validation.mass_kg", self.mass_kg)?;
        error::positive("validation.lf_m", self.lf_m)?;
        error::positive("validation.lr_m", self.lr_m)?;
        error::positive("validation.wheel_radius_m", self.wheel_radius_m)?;
        error::positive("validation.a_max_mps2", self.a_max_mps2)?;
        error::non_negative("validation.drag_mps2", self.drag_mps2)?;
        Ok(())
    }

    /// The analytic answer: a_y,max at a commanded a_x, or `None` where a_x is infeasible.
    pub fn analytic_ay_max(&self, ax_mps2: f64) -> Option<f64> {
        self.analytic_ay_max_mu(ax_mps2, 1.0)
    }

    /// The analytic answer at friction scale μ: a_y,max = √((μ·a_max)² − (a_x + d)²), or
    /// `None` where a_x is infeasible (the drag is not scaled).
    pub fn analytic_ay_max_mu(&self, ax_mps2: f64, mu: f64) -> Option<f64> {
        let a = self.a_max_mps2 * mu;
        let fx = ax_mps2 + self.drag_mps2;
        (fx.abs() <= a).then(|| (a * a - fx * fx).sqrt())
    }
}

/// The force-constrained point-mass model. See the module docs.
#[derive(Clone, Debug)]
pub struct PointMassValidation {
    p: ValidationParams,
    /// Friction scale μ: the force circle's radius is μ·a_max·m.
    mu: f64,
    /// Integrated state: the speed v [m/s].
    v_mps: f64,
    /// Terms that are constant while the inputs are held (see [`Held`]).
    held: Held,
    out: Outputs,
}

/// What one set of inputs fixes for the whole step. F_x does not depend on v, so F_x,
/// F_y,max and v̇ are computed once per input; each stage only evaluates F_y,req(v).
#[derive(Clone, Copy, Debug, Default)]
struct Held {
    /// tan δ / (l_f + l_r) [1/m]: a_y,req = v² · this.
    lateral_per_v2: f64,
    /// F_y,max / m [m/s²].
    ay_limit: f64,
    /// v̇ = (F_x − D + F_x,ext) / m [m/s²].
    v_dot: f64,
    /// F_x [N], for inspection.
    fx_n: f64,
}

impl PointMassValidation {
    /// Builds the model after checking its parameters.
    pub fn new(p: ValidationParams) -> Result<Self> {
        p.validate()?;
        Ok(Self {
            p,
            mu: 1.0,
            v_mps: 0.0,
            held: Held::default(),
            out: Outputs::default(),
        })
    }

    /// The model's parameters.
    pub fn params(&self) -> &ValidationParams {
        &self.p
    }

    /// a_y = F_y / m with F_y = clamp(m v² tan δ / (l_f + l_r), ±F_y,max).
    #[inline]
    fn lateral(&self, v: f64) -> f64 {
        let h = &self.held;
        (v * v * h.lateral_per_v2).clamp(-h.ay_limit, h.ay_limit)
    }

    /// ψ̇ = a_y / v, or the kinematic v tan δ / (l_f + l_r) below 1 m/s.
    #[inline]
    fn yaw_rate(&self, v: f64, a_y: f64) -> f64 {
        if v < 1.0 {
            v * self.held.lateral_per_v2
        } else {
            a_y / v
        }
    }
}

impl VehicleModel for PointMassValidation {
    fn mass_kg(&self) -> f64 {
        self.p.mass_kg
    }

    fn rolling_radii_m(&self) -> (f64, f64) {
        (self.p.wheel_radius_m, self.p.wheel_radius_m)
    }

    fn reset(&mut self, initial: &InitialState) {
        self.v_mps = initial.v_x_mps;
        self.set_inputs(&Inputs::default());
        let a_y = self.lateral(self.v_mps);
        self.out = Outputs {
            v_x_mps: self.v_mps,
            v_y_mps: 0.0,
            a_x_mps2: self.held.v_dot,
            a_y_mps2: a_y,
            yaw_rate_radps: self.yaw_rate(self.v_mps, a_y),
        };
    }

    fn set_friction_scale(&mut self, mu: f64) {
        self.mu = mu;
    }

    fn set_inputs(&mut self, inputs: &Inputs) {
        let p = &self.p;
        let m = p.mass_kg;
        let t = &inputs.wheel_torque_nm;
        let f_max = p.a_max_mps2 * self.mu * m;
        let fx_req = (t[0] + t[1] + t[2] + t[3]) / p.wheel_radius_m;
        let fx = fx_req.clamp(-f_max, f_max);
        let fy_max = crate::num::max0(f_max * f_max - fx * fx).sqrt();
        self.held = Held {
            lateral_per_v2: libm::tan(inputs.steering_rad) / (p.lf_m + p.lr_m),
            ay_limit: fy_max / m,
            v_dot: (fx - p.drag_mps2 * m + inputs.ext_force_x_n) / m,
            fx_n: fx,
        };
    }

    fn step(&mut self, dt_s: f64) {
        // a_x and ψ̇ come from the state before the step, a_y from the last stage
        // (qss-procedure.md §4); F_y,req uses each stage's own speed.
        let v0 = self.v_mps;
        let a_y0 = self.lateral(v0);
        let v_dot = self.held.v_dot;
        let mut v = Vector1::new(v0);
        let mut v_stage = v0;
        dormand_prince_step(&mut v, dt_s, |s| {
            v_stage = s[0];
            Vector1::new(v_dot)
        });
        self.v_mps = v[0];
        self.out = Outputs {
            v_x_mps: self.v_mps,
            v_y_mps: 0.0,
            a_x_mps2: v_dot,
            a_y_mps2: self.lateral(v_stage),
            yaw_rate_radps: self.yaw_rate(v0, a_y0),
        };
    }

    fn outputs(&self) -> Outputs {
        self.out
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &["fx_N", "fy_max_N"]
    }

    fn signals(&self, out: &mut [f64]) {
        out[0] = self.held.fx_n;
        out[1] = self.held.ay_limit * self.p.mass_kg;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn model_at(v: f64) -> PointMassValidation {
        let mut m = PointMassValidation::new(ValidationParams::default()).unwrap();
        m.reset(&InitialState {
            v_x_mps: v,
            wheel_speed_radps: [v / 0.3; 4],
        });
        m
    }

    #[test]
    fn coasting_decelerates_by_the_drag() {
        let mut m = model_at(40.0);
        m.step(0.004);
        // v̇ = −D/m = −2 exactly, integrated exactly by any Runge-Kutta method.
        assert_relative_eq!(m.outputs().a_x_mps2, -2.0, epsilon = 1e-12);
        assert_relative_eq!(m.outputs().v_x_mps, 40.0 - 0.008, epsilon = 1e-12);
    }

    #[test]
    fn kinematic_lateral_acceleration_below_the_limit() {
        let mut m = model_at(30.0);
        m.set_inputs(&Inputs {
            steering_rad: 0.01,
            wheel_torque_nm: [0.0, 0.0, 2.0 * 782.0 * 0.3 / 2.0, 2.0 * 782.0 * 0.3 / 2.0],
            ..Inputs::default()
        });
        m.step(0.004);
        let o = m.outputs();
        assert_relative_eq!(
            o.a_y_mps2,
            900.0 * libm::tan(0.01) / 3.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(o.yaw_rate_radps, o.a_y_mps2 / 30.0, max_relative = 1e-12);
        assert_relative_eq!(o.a_x_mps2, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn combined_force_is_clamped_to_the_circle() {
        let mut m = model_at(40.0);
        // Ask for F_x = 12·m and far more lateral force than is available.
        let t = 12.0 * 782.0 * 0.3 / 4.0;
        m.set_inputs(&Inputs {
            steering_rad: 0.5,
            wheel_torque_nm: [t; 4],
            ..Inputs::default()
        });
        m.step(0.004);
        assert_relative_eq!(
            m.outputs().a_y_mps2,
            (400.0_f64 - 144.0).sqrt(),
            max_relative = 1e-12
        );
    }

    #[test]
    fn invalid_parameters_name_the_field() {
        let p = ValidationParams {
            mass_kg: f64::NAN,
            ..ValidationParams::default()
        };
        let e = PointMassValidation::new(p).unwrap_err().to_string();
        assert!(e.contains("validation.mass_kg") && e.contains("NaN"), "{e}");
        let p = ValidationParams {
            mass_kg: -1.0,
            ..ValidationParams::default()
        };
        assert!(PointMassValidation::new(p).is_err());
    }

    #[test]
    fn analytic_envelope() {
        let p = ValidationParams::default();
        assert_relative_eq!(p.analytic_ay_max(0.0).unwrap(), 396.0_f64.sqrt());
        assert_eq!(p.analytic_ay_max(18.0), Some(0.0));
        assert_eq!(p.analytic_ay_max(18.01), None);
        assert_eq!(p.analytic_ay_max(-22.01), None);
    }
}

#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;

    fn stepped(v: f64, delta: f64, torque: f64) -> Outputs {
        let mut m = PointMassValidation::new(ValidationParams::default()).unwrap();
        m.reset(&InitialState {
            v_x_mps: v,
            wheel_speed_radps: [v / 0.3; 4],
        });
        m.set_inputs(&Inputs {
            steering_rad: delta,
            wheel_torque_nm: [torque; 4],
            ext_force_x_n: 0.0,
            ext_force_z_n: 0.0,
        });
        m.step(0.004);
        m.outputs()
    }

    proptest! {
        /// Mirrored steering mirrors a_y and the yaw rate; the combined acceleration never
        /// leaves the circle; everything stays finite.
        #[test]
        fn mirror_symmetry_and_the_circle(v in 1.5f64..90.0, delta in -0.6f64..0.6, torque in -8000.0f64..8000.0) {
            let left = stepped(v, delta, torque);
            let right = stepped(v, -delta, torque);
            prop_assert_eq!(left.a_y_mps2, -right.a_y_mps2);
            prop_assert_eq!(left.yaw_rate_radps, -right.yaw_rate_radps);
            prop_assert_eq!(left.a_x_mps2, right.a_x_mps2);
            let fx = (4.0 * torque / 0.3).clamp(-20.0 * 782.0, 20.0 * 782.0) / 782.0;
            prop_assert!(fx * fx + left.a_y_mps2 * left.a_y_mps2 <= 400.0 * (1.0 + 1e-12));
            prop_assert!(left.v_x_mps.is_finite() && left.a_y_mps2.is_finite());
        }
    }
}
