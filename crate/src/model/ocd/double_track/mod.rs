//! DOUBLE_TRACK vehicle dynamics (spec §4): 28 states, four tires and one aero model, all
//! resolved at construction and dispatched statically.

mod constants;
mod params;

pub use constants::{Constants, G_MPS2, MIRROR};
pub use params::{DoubleTrackParams, VD_PREFIX};

use super::aero::{AeroLoads, AeroModel};
use super::external::ExternalInfluences;
use super::lanes::fdlibm::atan;
use super::lanes::F4;
use super::math::clamp;
use super::state::*;
use super::table::Table;
use super::tire::TireModel;

/// What one right-hand-side evaluation reports besides the derivative (spec §4.11): the
/// model keeps the values of the last (6th) stage of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageReport {
    /// v_x of the stage [m/s].
    pub v_x_mps: f64,
    /// v_y of the stage [m/s].
    pub v_y_mps: f64,
    /// Yaw rate r of the stage [rad/s].
    pub yaw_rate_radps: f64,
    /// a_x = F_X/m [m/s²].
    pub a_x_mps2: f64,
    /// a_y = F_Y/m [m/s²].
    pub a_y_mps2: f64,
    /// ṙ [rad/s²].
    pub yaw_accel_radps2: f64,
    /// Vertical tire loads F_z per wheel [N].
    pub fz_n: [f64; 4],
    /// Tire-frame longitudinal forces F^t_x (after λ) [N].
    pub fx_tire_n: [f64; 4],
    /// Tire-frame lateral forces F^t_y (after λ and mirroring) [N].
    pub fy_tire_n: [f64; 4],
    /// Relaxed slips κ of the stage.
    pub kappa: [f64; 4],
    /// Relaxed slip angles α of the stage (OCD sign) [rad].
    pub alpha_rad: [f64; 4],
    /// Target slip angles α* of the stage [rad].
    pub alpha_target_rad: [f64; 4],
    /// Drivetrain load torques T_load [N m].
    pub load_torque_nm: [f64; 4],
    /// The aero loads.
    pub aero: AeroLoads,
}

/// The double-track dynamics with tire model `T` and aero model `A`.
#[derive(Clone, Debug)]
pub struct DoubleTrack<T: TireModel, A: AeroModel> {
    c: Constants,
    radius_scale: Table,
    tires: T,
    aero: A,
}

impl<T: TireModel, A: AeroModel> DoubleTrack<T, A> {
    /// Resolves validated parameters; `tires` are the per-wheel tire parameters.
    pub fn new(p: &DoubleTrackParams, tires: &[T::Params; 4], aero: A) -> Self {
        let c = Constants::new(p);
        Self {
            radius_scale: Table::new(&p.radius_scale_velocity_mps, &p.radius_scale_factors),
            tires: T::new(tires, c.camber_rad),
            aero,
            c,
        }
    }

    /// The derived constants.
    pub fn constants(&self) -> &Constants {
        &self.c
    }

    /// The longitudinal slip stiffnesses ∂F_x/∂κ of the four tires at κ = 0, α = 0 under
    /// loads `fz_n` [N per unit slip] (before λ), by a central difference over κ = ±1e-4.
    pub fn slip_stiffness_n(&self, fz_n: [f64; 4]) -> [f64; 4] {
        let dk = 1e-4;
        let fz = F4::new(fz_n.map(|f| f.max(0.001)));
        let at = |kappa: f64| self.tires.forces(F4::splat(kappa), F4::splat(0.0), fz)[0];
        ((at(dk) - at(-dk)) / (2.0 * dk)).to_array()
    }

    /// Evaluates the 28 vehicle-dynamics derivatives of `x` into `dx[0..28]` (spec §4).
    ///
    /// `delta_front_rad` is the front road-wheel angle (the rear wheels are not steered),
    /// `omega_lag` the wheel speeds the dynamics sees (one evaluation old, §1.4).
    #[inline(always)]
    pub fn eval(
        &self,
        x: &State,
        delta_front_rad: f64,
        omega_lag: &[f64; 4],
        ext: &ExternalInfluences,
        dx: &mut State,
        rep: &mut StageReport,
    ) {
        let c = &self.c;
        let (v_x, v_y, r) = (x[VX], x[VY], x[R]);
        let (z, phi, theta) = (x[Z], x[PHI], x[THETA]);
        let (v_z, p_rate, q_rate) = (x[VZ], x[P], x[Q]);

        // §4.2: effective steer angles δ_w + σ τ via the angle-sum identity; rear δ_w = 0.
        let (s_d, c_d) = libm::sincos(delta_front_rad);
        let mut sin_d = [0.0; 4];
        let mut cos_d = [0.0; 4];
        for i in 0..2 {
            let (s_t, c_t) = c.toe_sin_cos[i];
            sin_d[i] = s_d * c_t + c_d * s_t;
            cos_d[i] = c_d * c_t - s_d * s_t;
        }
        for i in 2..4 {
            (sin_d[i], cos_d[i]) = c.toe_sin_cos[i];
        }
        let (sin_d, cos_d) = (F4::new(sin_d), F4::new(cos_d));
        let radius_scale = self.radius_scale.eval(v_x);

        let at_rest =
            v_x * v_x < 0.001 && v_y * v_y < 0.001 && omega_lag.iter().all(|&w| w * w < 0.001);

        // §4.2 kinematics and §4.3 slips with relaxation, the four wheels as lanes.
        let lanes = |i: usize| F4::new([x[i], x[i + 1], x[i + 2], x[i + 3]]);
        let u = v_x + r * F4::new(c.u_lever_m);
        let w = v_y + r * F4::new(c.w_lever_m);
        let v_tx = cos_d * u + sin_d * w;
        let v_ty = -sin_d * u + cos_d * w;
        let r_d = F4::new(c.radius_m) * radius_scale;
        let v_r = r_d * F4::new(*omega_lag);
        let kappa_target = ((v_r - v_tx) / v_tx.max(F4::splat(3.0))).clamp(-1.0, 1.0);
        // −atan2(v_ty, max(1, v_tx)) = −atan(v_ty / max(1, v_tx)), the same bits for a
        // positive x (libm's atan2 is ±atan(|y/x|) there).
        let alpha_target = -atan(v_ty / v_tx.max(F4::splat(1.0)));
        let speed = v_tx.abs().clamp(10.0, 100.0);
        let kappa = lanes(KAPPA);
        let alpha = lanes(ALPHA);
        let kappa_dot = (kappa_target - kappa) / (0.3 / speed);
        let alpha_dot = (alpha_target - alpha) / (0.2 / speed);

        // §4.4 tire springs.
        let f_ts = (F4::new(c.tire_stiffness_npm) * (lanes(ZW) - F4::new(c.tire_static_m)))
            .min(F4::splat(-0.001));
        let fz = -f_ts;

        // §4.5 tire forces: relaxed slips, mirrored, λ-scaled, rotated to the body.
        let (f_tx, f_ty) = if at_rest {
            (F4::splat(0.0), F4::splat(0.0))
        } else {
            let q = F4::new(MIRROR);
            let lambda = F4::new(ext.lambda_mue);
            let [fx_hat, fy_hat] = self.tires.forces(kappa, q * alpha, fz);
            (lambda * fx_hat, q * lambda * fy_hat)
        };
        let fx = (cos_d * f_tx - sin_d * f_ty).to_array();
        let fy = (sin_d * f_tx + cos_d * f_ty).to_array();

        // §4.6 spring travel and damper speed.
        let (roll, pitch) = (F4::new(c.roll_lever_m), F4::new(c.pitch_lever_m));
        let e =
            (-F4::new(c.spring_static_m) + z + phi * roll + theta * pitch - lanes(ZW)).to_array();
        let e_dot = (v_z + p_rate * roll + q_rate * pitch - lanes(VZW)).to_array();

        // §4.7 rolling resistance and load torque.
        rep.load_torque_nm = ((f_tx + c.c_rr * fz) * r_d).to_array();
        rep.fx_tire_n = f_tx.to_array();
        rep.fy_tire_n = f_ty.to_array();
        rep.kappa = kappa.to_array();
        rep.alpha_rad = alpha.to_array();
        rep.alpha_target_rad = alpha_target.to_array();
        let (f_ts, fz) = (f_ts.to_array(), fz.to_array());
        for i in 0..4 {
            dx[KAPPA + i] = kappa_dot.lane(i);
            dx[ALPHA + i] = alpha_dot.lane(i);
        }

        // §4.6 suspension forces: spring, damper, anti-roll bar, roll/pitch-centre jacking.
        let ar_f = c.half_antiroll_npm[0] * (e[0] - e[1]);
        let ar_r = c.half_antiroll_npm[1] * (e[2] - e[3]);
        let antiroll = [ar_f, -ar_f, ar_r, -ar_r];
        let [s_f, s_r] = c.roll_center;
        let k_front = |f: f64| {
            if f < 0.0 {
                c.pitch_front[0]
            } else {
                c.pitch_front[1]
            }
        };
        let k_rear = |f: f64| {
            if f > 0.0 {
                c.pitch_rear[0]
            } else {
                c.pitch_rear[1]
            }
        };
        let jacking = [
            s_f * fy[0] + k_front(fx[0]) * fx[0],
            -s_f * fy[1] + k_front(fx[1]) * fx[1],
            s_r * fy[2] - k_rear(fx[2]) * fx[2],
            -s_r * fy[3] - k_rear(fx[3]) * fx[3],
        ];
        let mut f_sus = [0.0; 4];
        for i in 0..4 {
            f_sus[i] =
                c.spring_npm[i] * e[i] + c.damper_nspm[i] * e_dot[i] + antiroll[i] + jacking[i];
        }

        // §4.8 aerodynamics, §4.9 resultants.
        let aero = self
            .aero
            .loads(v_x, v_y, [ext.wind_mps[0], ext.wind_mps[1]], theta, z);
        let k_ls = clamp(0.2 * (v_x - 2.0), 0.0, 1.0);
        let sum_fx = fx[0] + fx[1] + fx[2] + fx[3];
        let sum_fy = fy[0] + fy[1] + fy[2] + fy[3];
        let sum_sus = f_sus[0] + f_sus[1] + f_sus[2] + f_sus[3];
        let f_x = sum_fx + aero.fx_n + k_ls * ext.force_n[0];
        let f_y = sum_fy + aero.fy_n + k_ls * ext.force_n[1];
        let f_z = -sum_sus - c.sprung_weight_n + aero.fz_n + ext.force_n[2];
        let [bf2, br2] = c.half_track_m;
        let m_z = c.l_f_m * (fy[0] + fy[1]) - c.l_r_m * (fy[2] + fy[3])
            + bf2 * (fx[1] - fx[0])
            + br2 * (fx[3] - fx[2])
            + ext.torque_nm[2];
        let m_y = -c.h_cg_m * sum_fx + c.l_f_m * (f_sus[0] + f_sus[1])
            - c.l_r_m * (f_sus[2] + f_sus[3])
            + c.static_pitch_nm
            + aero.my_nm
            + ext.torque_nm[1];
        let m_x = c.h_cg_m * sum_fy - bf2 * (f_sus[0] - f_sus[1]) - br2 * (f_sus[2] - f_sus[3])
            + ext.torque_nm[0];

        // §4.10 state equations.
        let (s_psi, c_psi) = libm::sincos(x[PSI]);
        let a_x = f_x / c.m_kg;
        let a_y = f_y / c.m_kg;
        let r_dot = m_z / c.i_z_kgm2;
        dx[X] = c_psi * v_x - s_psi * v_y;
        dx[Y] = s_psi * v_x + c_psi * v_y;
        dx[PSI] = r;
        dx[VX] = a_x + r * v_y;
        dx[VY] = a_y - r * v_x;
        dx[R] = r_dot;
        dx[Z] = v_z;
        dx[VZ] = f_z / c.m_s_kg;
        dx[PHI] = p_rate;
        dx[P] = m_x / c.i_x_kgm2;
        dx[THETA] = q_rate;
        dx[Q] = m_y / c.i_y_kgm2;
        for i in 0..4 {
            dx[ZW + i] = x[VZW + i];
            dx[VZW + i] = (f_sus[i] - f_ts[i] - c.wheel_weight_n[i]) / c.wheel_mass_kg[i];
        }

        rep.v_x_mps = v_x;
        rep.v_y_mps = v_y;
        rep.yaw_rate_radps = r;
        rep.a_x_mps2 = a_x;
        rep.a_y_mps2 = a_y;
        rep.yaw_accel_radps2 = r_dot;
        rep.fz_n = fz;
        rep.aero = aero;
    }
}
