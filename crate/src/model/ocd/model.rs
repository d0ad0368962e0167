//! The composed model WHEEL_TORQUE + PT1 + DOUBLE_TRACK (spec §1): 33 states, the
//! one-evaluation lag of the wheel speeds, and the outputs of the 6th stage.

use super::aero::AeroModel;
use super::double_track::{DoubleTrack, StageReport};
use super::drivetrain::WheelTorqueDrivetrain;
use super::external::ExternalInfluences;
use super::params::OcdParams;
use super::state::{State, DELTA, OMEGA, VX};
use super::steering::Pt1Steering;
use super::tire::TireModel;
use crate::integrate::{dormand_prince_step, dormand_prince_step_with_error};
use crate::model::FrictionAxles;
use crate::model::{InitialState, Inputs, Outputs, VehicleModel};

/// What the stage-6 evaluation reports (spec §1.5, §4.11).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    /// The vehicle-dynamics part.
    pub dynamics: StageReport,
    /// Wheel speeds ω of the stage [rad/s].
    pub wheel_speed_radps: [f64; 4],
    /// Steering actuator state δ of the stage [rad].
    pub steering_state_rad: f64,
    /// Front road-wheel angle δ + δ_off of the stage [rad].
    pub steering_wheel_angle_rad: f64,
}

/// The composed OCD model with tire model `T` and aero model `A`.
#[derive(Clone, Debug)]
pub struct Ocd<T: TireModel, A: AeroModel> {
    params: OcdParams,
    dynamics: DoubleTrack<T, A>,
    drivetrain: WheelTorqueDrivetrain,
    steering: Pt1Steering,
    /// The state x (spec §1.2).
    x: State,
    /// Ω^lag: the wheel speeds of the previous evaluation (spec §1.4).
    omega_lag: [f64; 4],
    /// Whether the vehicle dynamics sees Ω^lag (the spec's order, the default) or the ω of
    /// the state it evaluates ([`VehicleModel::set_wheel_speed_lag`]).
    lagged: bool,
    steering_request_rad: f64,
    wheel_torque_nm: [f64; 4],
    external: ExternalInfluences,
    /// The tires a friction scale μ applies to.
    friction_axles: FrictionAxles,
    report: Report,
    /// The last estimate of the stable step ([`VehicleModel::stable_step_s`]).
    stable_step: StableStep,
}

/// The wheel-mode stability limit of the step, with the loads and speed it was computed at
/// (it is recomputed when they move by more than [`StableStep::REUSE_SHARE`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct StableStep {
    fz_n: [f64; 4],
    v_x_mps: f64,
    lambda: [f64; 4],
    h_s: f64,
}

impl StableStep {
    /// Loads and speed may move by this share before the limit is computed again.
    const REUSE_SHARE: f64 = 0.02;

    fn still_holds(&self, fz: &[f64; 4], v_x: f64, lambda: &[f64; 4]) -> bool {
        let near = |a: f64, b: f64| (a - b).abs() <= Self::REUSE_SHARE * b.abs();
        self.h_s > 0.0
            && near(v_x, self.v_x_mps)
            && (0..4).all(|i| near(fz[i], self.fz_n[i]) && lambda[i] == self.lambda[i])
    }
}

impl<T: TireModel, A: AeroModel> Ocd<T, A> {
    /// Builds the model from validated parameters and its resolved tires and aero.
    pub(crate) fn build(params: &OcdParams, tires: &[T::Params; 4], aero: A) -> Self {
        let mut model = Self {
            dynamics: DoubleTrack::new(&params.vehicle, tires, aero),
            drivetrain: WheelTorqueDrivetrain::new(&params.drivetrain),
            steering: Pt1Steering::new(&params.steering),
            params: params.clone(),
            x: State::zeros(),
            omega_lag: [0.0; 4],
            lagged: true,
            steering_request_rad: 0.0,
            wheel_torque_nm: [0.0; 4],
            external: ExternalInfluences::default(),
            friction_axles: FrictionAxles::Both,
            report: Report::default(),
            stable_step: StableStep::default(),
        };
        model.reset_to_params();
        model
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &OcdParams {
        &self.params
    }

    /// The state x (after the last step).
    pub fn state(&self) -> &State {
        &self.x
    }

    /// What the last (6th) stage evaluation reported.
    pub fn report(&self) -> &Report {
        &self.report
    }

    /// The external influences in use.
    pub fn external(&self) -> &ExternalInfluences {
        &self.external
    }

    /// The tires [`crate::model::VehicleModel::set_friction_scale`] scales.
    pub fn friction_axles(&self) -> FrictionAxles {
        self.friction_axles
    }

    /// Chooses the tires a friction scale μ applies to (the others keep λ = 1).
    pub fn set_friction_axles(&mut self, axles: FrictionAxles) {
        self.friction_axles = axles;
    }

    /// Sets every external influence (force, torque, wind, λ). `set_inputs` later overwrites
    /// only the force's x and z.
    pub fn set_external(&mut self, ext: &ExternalInfluences) {
        self.external = *ext;
    }

    /// Puts the model into `x` with Ω^lag = 0, as upstream's reset does (spec §1.4).
    pub fn reset_to_state(&mut self, x: &State) {
        self.x = *x;
        self.omega_lag = [0.0; 4];
        self.report = Report {
            dynamics: StageReport {
                v_x_mps: x[VX],
                v_y_mps: x[super::state::VY],
                yaw_rate_radps: x[super::state::R],
                ..StageReport::default()
            },
            wheel_speed_radps: [x[OMEGA], x[OMEGA + 1], x[OMEGA + 2], x[OMEGA + 3]],
            steering_state_rad: x[DELTA],
            steering_wheel_angle_rad: self.steering.front_wheel_angle(x[DELTA]),
        };
    }

    /// The continuous right-hand side ẋ = f(x) under the current inputs, with the wheel
    /// speeds the dynamics sees equal to the ω of `x` (no one-evaluation lag, spec §1.4):
    /// the model's equations themselves, for steady-state solves and their Jacobians. The
    /// model's state and its reports are not touched.
    pub fn derivative(&self, x: &State) -> State {
        let mut dx = State::zeros();
        let delta = x[DELTA];
        dx[DELTA] = self.steering.derivative(delta, self.steering_request_rad);
        let wheel_angle = self.steering.front_wheel_angle(delta);
        let omega = [x[OMEGA], x[OMEGA + 1], x[OMEGA + 2], x[OMEGA + 3]];
        let mut report = StageReport::default();
        self.dynamics
            .eval(x, wheel_angle, &omega, &self.external, &mut dx, &mut report);
        let d_omega =
            self.drivetrain
                .derivative(&omega, &self.wheel_torque_nm, &report.load_torque_nm);
        for i in 0..4 {
            dx[OMEGA + i] = d_omega[i];
        }
        dx
    }

    /// Puts the model into the file's `initial_state.*`.
    pub fn reset_to_params(&mut self) {
        let x = self.params.initial_state.state();
        self.reset_to_state(&x);
    }
}

impl<T: TireModel, A: AeroModel> Ocd<T, A> {
    /// One Dormand–Prince step of size `h` (spec §1.4, §1.5), all of it inlined here.
    #[inline(always)]
    fn step_inline(&mut self, h: f64) {
        let (parts, x, omega_lag, report) = self.parts();
        dormand_prince_step(x, h, |s| parts.stage(s, omega_lag, report));
    }

    /// [`Ocd::step_inline`] compiled for AVX2: the same operations (the lanes' SSE2 ones
    /// VEX-encoded, with three operands instead of a copy first; no FMA, which would
    /// change the bits), so the same results as the SSE2 build, in fewer instructions.
    ///
    /// # Safety
    /// The CPU must support AVX and AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2")]
    unsafe fn step_avx(&mut self, h: f64) {
        // The closure is this function's own, so it is compiled with its features.
        let (parts, x, omega_lag, report) = self.parts();
        dormand_prince_step(x, h, |s| parts.stage(s, omega_lag, report));
    }

    /// What a step reads and writes: the evaluation's parts, the state, the wheel-speed lag
    /// and the report.
    fn parts(&mut self) -> (Parts<'_, T, A>, &mut State, &mut [f64; 4], &mut Report) {
        let parts = Parts {
            lagged: self.lagged,
            dynamics: &self.dynamics,
            drivetrain: &self.drivetrain,
            steering: &self.steering,
            request: self.steering_request_rad,
            torque: &self.wheel_torque_nm,
            external: &self.external,
        };
        (parts, &mut self.x, &mut self.omega_lag, &mut self.report)
    }
}

/// The parts of the model one right-hand-side evaluation reads (spec §1.4).
struct Parts<'a, T: TireModel, A: AeroModel> {
    /// Whether the vehicle dynamics sees Ω^lag or the stage's own ω.
    lagged: bool,
    dynamics: &'a DoubleTrack<T, A>,
    drivetrain: &'a WheelTorqueDrivetrain,
    steering: &'a Pt1Steering,
    request: f64,
    torque: &'a [f64; 4],
    external: &'a ExternalInfluences,
}

impl<T: TireModel, A: AeroModel> Parts<'_, T, A> {
    /// One evaluation of f(s): steering, vehicle dynamics with the lagged wheel speeds,
    /// drivetrain, then Ω^lag ← ω; `report` receives the stage's values.
    #[inline(always)]
    fn stage(&self, s: &State, omega_lag: &mut [f64; 4], report: &mut Report) -> State {
        let mut dx = State::zeros();
        // 2. Steering actuator from the current δ.
        let delta = s[DELTA];
        dx[DELTA] = self.steering.derivative(delta, self.request);
        let wheel_angle = self.steering.front_wheel_angle(delta);
        // 3. Vehicle dynamics with the lagged wheel speeds (or the stage's own).
        let omega = [s[OMEGA], s[OMEGA + 1], s[OMEGA + 2], s[OMEGA + 3]];
        self.dynamics.eval(
            s,
            wheel_angle,
            if self.lagged { omega_lag } else { &omega },
            self.external,
            &mut dx,
            &mut report.dynamics,
        );
        // 4. Drivetrain with the current ω, then Ω^lag ← ω.
        let d_omega =
            self.drivetrain
                .derivative(&omega, self.torque, &report.dynamics.load_torque_nm);
        for i in 0..4 {
            dx[OMEGA + i] = d_omega[i];
        }
        *omega_lag = omega;
        report.wheel_speed_radps = omega;
        report.steering_state_rad = delta;
        report.steering_wheel_angle_rad = wheel_angle;
        dx
    }
}

impl<T: TireModel, A: AeroModel> VehicleModel for Ocd<T, A> {
    fn mass_kg(&self) -> f64 {
        self.params().vehicle.mass_vehicle_kg
    }

    fn rolling_radii_m(&self) -> (f64, f64) {
        let v = &self.params().vehicle;
        (v.rolling_radius_front_m, v.rolling_radius_rear_m)
    }

    /// μ becomes λ (`lambda_mue`) on the tires of [`Ocd::friction_axles`] (all four by
    /// default), 1 on the others; the other external influences stay.
    fn set_friction_scale(&mut self, mu: f64) {
        let mut ext = *self.external();
        ext.lambda_mue = self.friction_axles().wheel_scales(mu);
        self.set_external(&ext);
    }

    /// Without the lag every stage's vehicle dynamics sees the stage's own ω: the spec's
    /// equations (§3, §4) evaluated in a consistent order, so a step of size h differs from
    /// the continuous motion by O(h⁵) instead of the lag's O(h). MF52 at v = 10 m/s,
    /// g̃ = 34.3 m/s², a_x = −30 m/s², δ = 0.205 rad held from straight running: with the
    /// lag at 2 ms (substeps of a third of the stable step) the braked inner front wheel's
    /// slip oscillates and a_y swings by 5.6 m/s²; without it the car holds
    /// a_y cosβ = 6.078838 at 2 ms and 6.078837 at 0.25 ms in substeps of 1/50 of the
    /// stable step, and both start to oscillate at δ = 0.21 (the wheel mode's own
    /// instability at its force peak).
    fn set_wheel_speed_lag(&mut self, lagged: bool) {
        self.lagged = lagged;
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &super::SIGNAL_NAMES
    }

    fn signals(&self, out: &mut [f64]) {
        let r = self.report();
        let d = &r.dynamics;
        let x = self.state();
        let groups = [
            d.fz_n,
            d.fx_tire_n,
            d.fy_tire_n,
            d.kappa,
            d.alpha_rad,
            r.wheel_speed_radps,
            d.load_torque_nm,
        ];
        for (g, values) in groups.iter().enumerate() {
            out[4 * g..4 * g + 4].copy_from_slice(values);
        }
        out[28] = r.steering_state_rad;
        out[29] = r.steering_wheel_angle_rad;
        out[30] = x[super::state::Z];
        out[31] = x[super::state::PHI];
        out[32] = x[super::state::THETA];
    }

    /// Every state 0 but v_x and the four ω; inputs and the external force
    /// zeroed (torque, wind and λ of [`Ocd::set_external`] stay).
    fn reset(&mut self, initial: &InitialState) {
        let mut x = State::zeros();
        x[VX] = initial.v_x_mps;
        for i in 0..4 {
            x[OMEGA + i] = initial.wheel_speed_radps[i];
        }
        self.steering_request_rad = 0.0;
        self.wheel_torque_nm = [0.0; 4];
        self.external.force_n = [0.0; 3];
        self.reset_to_state(&x);
    }

    fn set_inputs(&mut self, inputs: &Inputs) {
        self.steering_request_rad = inputs.steering_rad;
        self.wheel_torque_nm = inputs.wheel_torque_nm;
        self.external.force_n[0] = inputs.ext_force_x_n;
        self.external.force_n[2] = inputs.ext_force_z_n;
    }

    /// One Dormand–Prince step of size `h` (spec §1.4, §1.5).
    fn step(&mut self, h: f64) {
        #[cfg(target_arch = "x86_64")]
        if avx::available() {
            // SAFETY: the CPU has AVX and AVX2 (checked at run time).
            unsafe { self.step_avx(h) };
            return;
        }
        self.step_inline(h);
    }

    /// The step with its embedded error estimate: k₇ = f(x₁) is evaluated on a copy of the
    /// wheel-speed lag and a scratch report, so the model is left exactly as
    /// [`VehicleModel::step`] leaves it. The error is the largest of |eᵢ| / sᵢ over the
    /// states that feed back (positions and yaw angle do not), sᵢ the state's scale
    /// ([`super::state::ERROR_SCALE`]).
    fn step_with_error(&mut self, h: f64) -> f64 {
        let (parts, x, omega_lag, report) = self.parts();
        let partial = dormand_prince_step_with_error(x, h, |s| parts.stage(s, omega_lag, report));
        let (mut lag, mut scratch) = (*omega_lag, *report);
        let k7 = parts.stage(x, &mut lag, &mut scratch);
        let err = partial + k7 * (crate::integrate::embedded::E7 * h);
        let mut worst = 0.0f64;
        for i in 0..super::state::N {
            worst = worst.max(err[i].abs() / super::state::ERROR_SCALE[i]);
        }
        worst
    }

    /// The wheel-spin/slip loop is what limits the step (spec §8.8). Linearised at the
    /// wheel's load F_z and speed v (relaxation T_x = 0.3 m / clamp(v, 10, 100), target slip
    /// (r ω − v)/max(3, v), slip stiffness K = ∂F_x/∂κ at κ = 0), each wheel is a damped
    /// oscillator λ² + 2σλ + ω₀² = 0 with σ = 1/(2 T_x) and
    /// ω₀² = r² K / (I T_x max(3, v)). The one-evaluation lag of the wheel speeds (spec §1.4,
    /// where the model runs with it: the reference procedure) feeds energy into it: with it
    /// the 6-stage step of size h grows the oscillation by about 0.17 h ω₀² per second, so it
    /// is stable for h < 6 σ / ω₀² (measured on MF52 at
    /// v = 10…40 m/s, g̃ = 9.81…34.3 m/s²: stable at 1 ms and unstable at 2 ms at v = 10,
    /// g̃ = 34.3, where ω₀ = 250 rad/s and σ = 17 s⁻¹; stable at 2 ms and unstable at 4 ms
    /// at v = 20, g̃ = 34.3). Overdamped wheels (σ > ω₀) are far inside the stable region at
    /// any step gggv allows. Below 10 m/s the stable step falls faster than this estimate (in
    /// proportion to v, as T_x stops shrinking), so it is scaled by v / 10 there: MF52 at
    /// v = 7, g̃ = 14.7, a_x = −10, δ = 0.2695 rad held from straight running, substeps of a
    /// third of the estimate let the braked inner front wheel's slip oscillate, growing from
    /// about 18 s on (a_y cosβ swinging ±0.7 m/s² by 40 s), while 0.7/3 and 1/6 of it, and
    /// 0.5 ms steps, hold a_y cosβ = 3.9327 m/s² to within 1e-4. Without the lag (the gggv
    /// procedure) the same rule applies: it is the more cautious there.
    fn stable_step_s(&mut self) -> f64 {
        let d = &self.report.dynamics;
        let (fz, v_x, lambda) = (d.fz_n, d.v_x_mps, self.external.lambda_mue);
        if self.stable_step.still_holds(&fz, v_x, &lambda) {
            return self.stable_step.h_s;
        }
        let c = self.dynamics.constants();
        let inertia = self
            .drivetrain
            .effective_inertia_kgm2(&self.report.wheel_speed_radps);
        let speed = v_x.abs().clamp(10.0, 100.0);
        let t_x = 0.3 / speed;
        let sigma = 0.5 / t_x;
        let mut h = f64::INFINITY;
        let stiffness = self.dynamics.slip_stiffness_n(fz);
        for i in 0..4 {
            let k = lambda[i].abs() * stiffness[i];
            let r = c.radius_m[i];
            let w2 = r * r * k / (inertia[i] * t_x * v_x.max(3.0));
            if w2 > sigma * sigma {
                h = h.min(6.0 * sigma / w2);
            }
        }
        let h = if v_x.abs() < 10.0 {
            h * v_x.abs() / 10.0
        } else {
            h
        };
        self.stable_step = StableStep {
            fz_n: fz,
            v_x_mps: v_x,
            lambda,
            h_s: h,
        };
        h
    }

    /// The stage-6 wheel speeds (spec §4.11).
    fn wheel_speeds_radps(&self) -> Option<[f64; 4]> {
        Some(self.report.wheel_speed_radps)
    }

    /// The stage-6 values (spec §4.11).
    fn outputs(&self) -> Outputs {
        let d = &self.report.dynamics;
        Outputs {
            v_x_mps: d.v_x_mps,
            v_y_mps: d.v_y_mps,
            a_x_mps2: d.a_x_mps2,
            a_y_mps2: d.a_y_mps2,
            yaw_rate_radps: d.yaw_rate_radps,
        }
    }
}

/// Whether the CPU runs [`Ocd`]'s AVX2 step (detected once; `std` caches it).
#[cfg(target_arch = "x86_64")]
mod avx {
    /// AVX and AVX2 are available.
    #[inline]
    pub fn available() -> bool {
        std::arch::is_x86_feature_detected!("avx2")
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::model::ocd::{build, OcdVisitor};

    /// Steps every built-in parameter set both ways, from S1-like driving (spec §10.3) with
    /// the start-up transient, and compares the states bit for bit (NaN with NaN: LINEAR
    /// diverges, and a NaN's payload is not a result).
    struct SameBits;

    impl OcdVisitor for SameBits {
        type Output = ();
        fn visit<T: TireModel, A: AeroModel>(self, mut a: Ocd<T, A>) {
            crate::model::ocd::scenario::start_s1(&mut a, 150.0, 0.05);
            let mut b = a.clone();
            for n in 0..1500 {
                a.step_inline(4e-4);
                // SAFETY: only with AVX2 present.
                unsafe { b.step_avx(4e-4) };
                let differ: Vec<usize> = (0..super::super::state::N)
                    .filter(|&i| {
                        let (p, q) = (a.x[i], b.x[i]);
                        p.to_bits() != q.to_bits() && !(p.is_nan() && q.is_nan())
                    })
                    .collect();
                assert!(
                    differ.is_empty(),
                    "step {n}: states {differ:?}: {:?} {:?}",
                    a.x[differ[0]],
                    b.x[differ[0]]
                );
            }
        }
    }

    #[test]
    fn the_avx2_step_is_the_sse2_steps_bits() {
        if !avx::available() {
            return;
        }
        for name in crate::model::ocd::BUILTIN_NAMES {
            let params = OcdParams::builtin(name).unwrap();
            build(&params, SameBits).unwrap();
        }
    }
}
