//! An independent oracle for the QSS driver (issue 9, item 5).
//!
//! A single-track (bicycle) model is defined here, outside the crate. Its largest
//! open-loop-stable a_y,corr is computed without any time simulation: the steady states
//! (v̇_x = v̇_y = ṙ = 0 at speed v, with the wheel torque the speed controller must supply)
//! are continued in arclength from straight running (δ = 0) upwards, and the limit is either
//! the first maximum of a_y,corr on the stable branch (understeer) or the point where the
//! branch loses stability (a fold, det J = 0: oversteer). The QSS driver must find the same
//! limit by simulation.
//!
//! # Model
//!
//! States v_x, v_y, r (body frame at the CoG). Wheel forces along the wheel F_xf, F_xr =
//! (axle torque) / R, no wheel dynamics. Normal loads with the emulated vertical force and
//! the pitch transfer of the wheel forces at the ground (h above):
//! W = m·9.81 − F_z,ext, F_zf = W·l_r/l − (F_xf + F_xr)·h/l, F_zr = W·l_f/l + (F_xf + F_xr)·h/l
//! (each through a smooth floor s(u) = (u + √(u² + ε²))/2, ε = 50 N, which only acts in wild
//! transients). Lateral axle forces, combined slip on a friction circle and a Magic-Formula
//! shape with a peak:
//! D_i = μ_i F_zi·√s(1 − (F_xi / μ_i F_zi)²) (ε = 0.01), B_i = C_i / (S·D_i),
//! F_yi = D_i sin(S·atan(B_i α_i)), α_f = δ − atan((v_y + l_f r)/v_x), α_r = −atan((v_y − l_r r)/v_x).
//! Body forces X = F_xf cosδ − F_yf sinδ + F_xr − c_d v_x|v_x| + F_x,ext,
//! Y = F_xf sinδ + F_yf cosδ + F_yr, N = l_f (F_xf sinδ + F_yf cosδ) − l_r F_yr, and
//! m(v̇_x − r v_y) = X, m(v̇_y + r v_x) = Y, I_z ṙ = N. Outputs a_x = X/m (net, with the
//! external force), a_y = Y/m.
//!
//! # Stability
//!
//! The driver holds the speed, so the lateral dynamics are taken at fixed speed: the
//! model under an ideal speed controller (the torque T chosen so that v̇ = 0, v_x = √(v² −
//! v_y²)), linearised in (v_y, r). With A = ∂(v̇_x, v̇_y, ṙ)/∂(v_x, v_y, r), b = ∂/∂T and
//! g = (v_x, v_y, 0) (the speed's gradient), the reduced dynamics are P·A on the tangent
//! space {g·x = 0} with P = I − b gᵀ / (gᵀ b); in the coordinates (v_y, r) this is the 2×2
//! J_red. Its determinant vanishes exactly where the steady-state Jacobian of (v̇, speed
//! constraint) in (v_x, v_y, r, T) is singular, i.e. at the fold of the branch in δ, and
//! (Schur complement) also where the car with the real PI speed loop has a zero eigenvalue;
//! a Hopf crossing (trace ≥ 0 first) would make the oracle panic.

use gggv::integrate::dormand_prince_step;
use gggv::maneuver::{self, DriveSettings, ManeuverSettings, RunResult, Status, Target, G_MPS2};
use gggv::model::{InitialState, Inputs, Outputs, VehicleModel};
use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector3};

type V5 = SVector<f64, 5>;

/// Integration step of the QSS runs [s].
const DT_S: f64 = 0.004;
/// The QSS result must be within this fraction of the oracle (the fold of the final holds
/// is within 0.05 % of it; the √-law fit alone, as the result, was up to 0.48 % above).
const REL_TOL: f64 = 0.002;
/// At the planner grid's corner (v = 90, g̃ = 30) the oversteering car's fold lies about 6 %
/// above the best steady hold (the branch is that steep there), and the result is the √-law
/// fit through the holds: within this fraction of the oracle.
const CORNER_FOLD_REL_TOL: f64 = 0.003;
/// Smooth floor of the normal loads [N].
const EPS_FZ_N: f64 = 50.0;
/// Smooth floor of the combined-slip lateral share (1 − (F_x / μF_z)²).
const EPS_GRIP: f64 = 0.01;
const SPEED_MPS: f64 = 25.0;

/// s(u) = (u + √(u² + ε²)) / 2: a smooth max(u, 0).
fn smooth_pos(u: f64, eps: f64) -> f64 {
    0.5 * (u + (u * u + eps * eps).sqrt())
}

#[derive(Clone, Copy, Debug)]
struct Params {
    mass_kg: f64,
    yaw_inertia_kgm2: f64,
    /// CoG to front / rear axle [m].
    lf_m: f64,
    lr_m: f64,
    cog_height_m: f64,
    radius_m: f64,
    /// Aerodynamic drag F = c_d·v_x² [N per (m/s)²].
    drag: f64,
    /// Cornering stiffness per axle (front, rear) [N/rad].
    stiffness: (f64, f64),
    /// Friction coefficient per axle (front, rear).
    mu: (f64, f64),
    /// Magic-Formula shape factor S (> 1: the force peaks, then falls to D sin(Sπ/2)).
    shape: f64,
}

/// Front-heavy, more grip at the rear: the front saturates first (an understeer peak).
const UNDERSTEER: Params = Params {
    mass_kg: 1200.0,
    yaw_inertia_kgm2: 1500.0,
    lf_m: 1.1,
    lr_m: 1.5,
    cog_height_m: 0.5,
    radius_m: 0.3,
    drag: 0.4,
    stiffness: (70_000.0, 110_000.0),
    mu: (0.9, 1.1),
    shape: 1.4,
};

/// Rear-heavy, less grip at the rear: the rear saturates first and the car spins (a fold).
const OVERSTEER: Params = Params {
    mass_kg: 1200.0,
    yaw_inertia_kgm2: 1500.0,
    lf_m: 1.45,
    lr_m: 1.15,
    cog_height_m: 0.5,
    radius_m: 0.3,
    drag: 0.4,
    stiffness: (80_000.0, 100_000.0),
    mu: (1.1, 0.9),
    shape: 1.4,
};

impl Params {
    fn wheelbase_m(&self) -> f64 {
        self.lf_m + self.lr_m
    }

    /// Lateral force of one axle with capacity μF_z reduced by its longitudinal force.
    fn axle_lateral(&self, stiffness: f64, mu_fz: f64, fx: f64, alpha: f64) -> f64 {
        let k = fx / mu_fz;
        let d = mu_fz * smooth_pos(1.0 - k * k, EPS_GRIP).sqrt();
        let b = stiffness / (self.shape * d);
        d * libm::sin(self.shape * libm::atan(b * alpha))
    }

    /// Net body force X (with the external force), Y and yaw moment N.
    fn forces(&self, mu_scale: f64, x: &Vector3<f64>, inp: &Inputs) -> Vector3<f64> {
        let (vx, vy, r) = (x[0], x[1], x[2]);
        let t = inp.wheel_torque_nm;
        let fxf = (t[0] + t[1]) / self.radius_m;
        let fxr = (t[2] + t[3]) / self.radius_m;
        let l = self.wheelbase_m();
        let weight = self.mass_kg * G_MPS2 - inp.ext_force_z_n;
        let transfer = (fxf + fxr) * self.cog_height_m / l;
        let fzf = smooth_pos(weight * self.lr_m / l - transfer, EPS_FZ_N);
        let fzr = smooth_pos(weight * self.lf_m / l + transfer, EPS_FZ_N);
        let delta = inp.steering_rad;
        let alpha_f = delta - libm::atan((vy + self.lf_m * r) / vx);
        let alpha_r = -libm::atan((vy - self.lr_m * r) / vx);
        let fyf = self.axle_lateral(self.stiffness.0, mu_scale * self.mu.0 * fzf, fxf, alpha_f);
        let fyr = self.axle_lateral(self.stiffness.1, mu_scale * self.mu.1 * fzr, fxr, alpha_r);
        let (s, c) = (libm::sin(delta), libm::cos(delta));
        let front_y = fxf * s + fyf * c;
        Vector3::new(
            fxf * c - fyf * s + fxr - self.drag * vx * vx.abs() + inp.ext_force_x_n,
            front_y + fyr,
            self.lf_m * front_y - self.lr_m * fyr,
        )
    }

    /// (v̇_x, v̇_y, ṙ).
    fn derivative(&self, mu_scale: f64, x: &Vector3<f64>, inp: &Inputs) -> Vector3<f64> {
        let f = self.forces(mu_scale, x, inp);
        Vector3::new(
            f[0] / self.mass_kg + x[2] * x[1],
            f[1] / self.mass_kg - x[2] * x[0],
            f[2] / self.yaw_inertia_kgm2,
        )
    }
}

/// The single-track model as a black box for the driver.
#[derive(Clone, Debug)]
struct SingleTrack {
    p: Params,
    mu_scale: f64,
    state: Vector3<f64>,
    inputs: Inputs,
    out: Outputs,
}

impl SingleTrack {
    fn new(p: Params) -> Self {
        let mut m = Self {
            p,
            mu_scale: 1.0,
            state: Vector3::zeros(),
            inputs: Inputs::default(),
            out: Outputs::default(),
        };
        m.reset(&InitialState {
            v_x_mps: SPEED_MPS,
            wheel_speed_radps: [0.0; 4],
        });
        m
    }

    fn update_outputs(&mut self) {
        let f = self.p.forces(self.mu_scale, &self.state, &self.inputs);
        self.out = Outputs {
            v_x_mps: self.state[0],
            v_y_mps: self.state[1],
            a_x_mps2: f[0] / self.p.mass_kg,
            a_y_mps2: f[1] / self.p.mass_kg,
            yaw_rate_radps: self.state[2],
        };
    }
}

impl VehicleModel for SingleTrack {
    fn mass_kg(&self) -> f64 {
        self.p.mass_kg
    }
    fn rolling_radii_m(&self) -> (f64, f64) {
        (self.p.radius_m, self.p.radius_m)
    }
    fn reset(&mut self, initial: &InitialState) {
        self.state = Vector3::new(initial.v_x_mps, 0.0, 0.0);
        self.inputs = Inputs::default();
        self.mu_scale = 1.0;
        self.update_outputs();
    }
    fn set_friction_scale(&mut self, mu: f64) {
        self.mu_scale = mu;
        self.update_outputs();
    }
    fn set_inputs(&mut self, inputs: &Inputs) {
        self.inputs = *inputs;
    }
    fn step(&mut self, dt_s: f64) {
        let (p, mu, inp) = (self.p, self.mu_scale, self.inputs);
        dormand_prince_step(&mut self.state, dt_s, |x| p.derivative(mu, x, &inp));
        self.update_outputs();
    }
    fn outputs(&self) -> Outputs {
        self.out
    }
}

// ------------------------------------------------------------------------------------------
// The oracle: steady states by Newton, continued in arclength, stability from J_red.
// ------------------------------------------------------------------------------------------

/// A steady state z = (v_x, v_y, r, T, δ) with what the driver would report there.
#[derive(Clone, Copy, Debug)]
struct Point {
    z: V5,
    ay_corr: f64,
    ay_vf: f64,
    beta: f64,
    det: f64,
    trace: f64,
}

impl Point {
    fn stable(&self) -> bool {
        self.det > 0.0 && self.trace < 0.0
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum LimitKind {
    /// First maximum of a_y,corr on the stable branch.
    Peak,
    /// The branch loses stability (det J_red = 0).
    Fold,
}

#[derive(Clone, Copy, Debug)]
struct Limit {
    kind: LimitKind,
    at: Point,
    /// a_y,corr where a_y·cosβ peaks (what the driver's running maximum picks), if that
    /// peak lies on the stable branch.
    ay_corr_at_vf_peak: Option<f64>,
}

struct Oracle {
    p: Params,
    mu: f64,
    v: f64,
    ax: f64,
    gz: f64,
    drive: DriveSettings,
    /// Relative finite-difference step of the Jacobians (in units of `scale`).
    fd: f64,
}

impl Oracle {
    fn new(p: Params, ax: f64) -> Self {
        Self::at(p, ax, SPEED_MPS, G_MPS2)
    }

    /// The oracle at speed `v` [m/s] and apparent vertical acceleration `gz` [m/s²].
    fn at(p: Params, ax: f64, v: f64, gz: f64) -> Self {
        Self {
            p,
            mu: 1.0,
            v,
            ax,
            gz,
            drive: DriveSettings::default(),
            fd: 1e-5,
        }
    }

    /// Typical sizes of (v_x, v_y, r, T, δ): the continuation works in z / scale.
    fn scale(&self) -> V5 {
        V5::new(self.v, 1.0, 10.0 / self.v, 1000.0, 0.02)
    }

    fn inputs(&self, z: &V5) -> Inputs {
        Inputs {
            steering_rad: z[4],
            wheel_torque_nm: self.drive.split(z[3]),
            ext_force_x_n: -self.p.mass_kg * self.ax,
            ext_force_z_n: -self.p.mass_kg * (self.gz - G_MPS2),
        }
    }

    fn f(&self, z: &V5) -> Vector3<f64> {
        self.p
            .derivative(self.mu, &Vector3::new(z[0], z[1], z[2]), &self.inputs(z))
    }

    /// The four steady-state equations of the scaled unknowns u.
    fn residual(&self, u: &V5) -> SVector<f64, 4> {
        let z = u.component_mul(&self.scale());
        let f = self.f(&z);
        SVector::<f64, 4>::new(f[0], f[1], f[2], z[0].hypot(z[1]) - self.v)
    }

    fn jacobian(&self, u: &V5) -> SMatrix<f64, 4, 5> {
        let mut j = SMatrix::<f64, 4, 5>::zeros();
        for c in 0..5 {
            let mut up = *u;
            let mut dn = *u;
            up[c] += self.fd;
            dn[c] -= self.fd;
            j.set_column(
                c,
                &((self.residual(&up) - self.residual(&dn)) / (2.0 * self.fd)),
            );
        }
        j
    }

    /// Newton on [residual(u); t·u − σ] = 0 (σ = t·u_pred: a hyperplane through u_pred).
    fn correct(&self, guess: &V5, t: &V5, sigma: f64) -> Option<V5> {
        let mut u = *guess;
        for _ in 0..40 {
            let r = self.residual(&u);
            let j = self.jacobian(&u);
            let mut h = SMatrix::<f64, 5, 5>::zeros();
            h.fixed_view_mut::<4, 5>(0, 0).copy_from(&j);
            h.set_row(4, &t.transpose());
            let rhs = V5::new(r[0], r[1], r[2], r[3], t.dot(&u) - sigma);
            let du = h.lu().solve(&rhs)?;
            u -= du;
            if !u.iter().all(|x| x.is_finite()) {
                return None;
            }
            if du.amax() < 1e-13 {
                return Some(u);
            }
        }
        None
    }

    /// Unit tangent of the branch at u, oriented like `prev`.
    fn tangent(&self, u: &V5, prev: &V5) -> V5 {
        let mut h = SMatrix::<f64, 5, 5>::zeros();
        h.fixed_view_mut::<4, 5>(0, 0).copy_from(&self.jacobian(u));
        h.set_row(4, &prev.transpose());
        let t = h
            .lu()
            .solve(&V5::new(0.0, 0.0, 0.0, 0.0, 1.0))
            .expect("regular branch");
        t.normalize()
    }

    /// The lateral Jacobian at fixed speed in (v_y, r) (see the module docs).
    fn lateral_jacobian(&self, z: &V5) -> Matrix2<f64> {
        let s = self.scale();
        let mut a = Matrix3::zeros();
        let mut b = Vector3::zeros();
        for c in 0..4 {
            let h = self.fd * s[c];
            let mut up = *z;
            let mut dn = *z;
            up[c] += h;
            dn[c] -= h;
            let col = (self.f(&up) - self.f(&dn)) / (2.0 * h);
            if c < 3 {
                a.set_column(c, &col);
            } else {
                b = col;
            }
        }
        let g = Vector3::new(z[0], z[1], 0.0);
        let p = Matrix3::identity() - b * g.transpose() / g.dot(&b);
        let e = SMatrix::<f64, 3, 2>::new(-z[1] / z[0], 0.0, 1.0, 0.0, 0.0, 1.0);
        let m = p * a * e;
        Matrix2::new(m[(1, 0)], m[(1, 1)], m[(2, 0)], m[(2, 1)])
    }

    fn point(&self, u: &V5) -> Point {
        let z = u.component_mul(&self.scale());
        let f = self
            .p
            .forces(self.mu, &Vector3::new(z[0], z[1], z[2]), &self.inputs(&z));
        let ay = f[1] / self.p.mass_kg;
        let beta = libm::atan(z[1] / z[0]);
        let ay_vf = ay * libm::cos(beta);
        let j = self.lateral_jacobian(&z);
        Point {
            z,
            ay_corr: ay_vf - self.ax * libm::sin(beta),
            ay_vf,
            beta,
            det: j.determinant(),
            trace: j.trace(),
        }
    }

    /// Golden-section maximum of `q` on the branch through the hyperplanes t·u = t·u0 + σ,
    /// σ ∈ [0, span].
    fn maximise(&self, u0: &V5, t: &V5, span: f64, q: impl Fn(&Point) -> f64) -> Point {
        let at = |sigma: f64| {
            let u = self
                .correct(&(u0 + t * sigma), t, t.dot(u0) + sigma)
                .expect("branch point");
            self.point(&u)
        };
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (0.0, span);
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut qc, mut qd) = (q(&at(c)), q(&at(d)));
        while b - a > 1e-10 * span {
            if qc > qd {
                b = d;
                d = c;
                qd = qc;
                c = b - g * (b - a);
                qc = q(&at(c));
            } else {
                a = c;
                c = d;
                qc = qd;
                d = a + g * (b - a);
                qd = q(&at(d));
            }
        }
        at(0.5 * (a + b))
    }

    /// Follows the branch from straight running to its limit.
    fn limit(&self) -> Limit {
        let s = self.scale();
        let p = &self.p;
        let t_guess = self.drive.torque_for_force(
            p.mass_kg * self.ax + p.drag * self.v * self.v,
            (p.radius_m, p.radius_m),
        );
        let e_delta = V5::new(0.0, 0.0, 0.0, 0.0, 1.0);
        let guess = V5::new(self.v, 0.0, 0.0, t_guess, 0.0).component_div(&s);
        let u0 = self
            .correct(&guess, &e_delta, 0.0)
            .expect("straight running");
        let t0 = self.tangent(&u0, &e_delta);
        let first = self.point(&u0);
        assert!(first.stable(), "straight running unstable: {first:?}");
        let torque_sign = u0[3].signum();
        // (u, t, point) of every accepted branch point.
        let mut branch = vec![(u0, t0, first)];
        let mut h = 0.05;
        let mut vf_peak: Option<Point> = None;
        let mut corr_peak: Option<Point> = None;
        let peak = |at: Point, vf: Option<Point>| Limit {
            kind: LimitKind::Peak,
            at,
            ay_corr_at_vf_peak: vf.map(|v| v.ay_corr),
        };
        for _ in 0..100_000 {
            let (u, t, last) = *branch.last().unwrap();
            let Some(un) = self.correct(&(u + t * h), &t, t.dot(&u) + h) else {
                h *= 0.5;
                assert!(h > 1e-9, "continuation stuck at {last:?}");
                continue;
            };
            let tn = self.tangent(&un, &t);
            let pn = self.point(&un);
            assert_eq!(un[3].signum(), torque_sign, "the torque changed sign");
            if !pn.stable() {
                if let Some(at) = corr_peak {
                    return peak(at, vf_peak);
                }
                assert!(
                    last.trace < 0.0 && pn.det <= 0.0,
                    "Hopf, not a fold: {pn:?}"
                );
                // Bisect the hyperplane offset to the last stable point.
                let (mut lo, mut hi) = (0.0, h);
                let mut at_lo = last;
                while hi - lo > 1e-12 {
                    let mid = 0.5 * (lo + hi);
                    let um = self.correct(&(u + t * mid), &t, t.dot(&u) + mid).unwrap();
                    let pm = self.point(&um);
                    if pm.stable() {
                        (lo, at_lo) = (mid, pm);
                    } else {
                        hi = mid;
                    }
                }
                return Limit {
                    kind: LimitKind::Fold,
                    at: at_lo,
                    ay_corr_at_vf_peak: vf_peak.map(|v| v.ay_corr),
                };
            }
            // A maximum lies between the point before the last and the new one.
            let (ub, tb, _) = branch[branch.len().saturating_sub(2)];
            let span = tb.dot(&(un - ub));
            if vf_peak.is_none() && pn.ay_vf < last.ay_vf {
                vf_peak = Some(self.maximise(&ub, &tb, span, |q| q.ay_vf));
            }
            if corr_peak.is_none() && pn.ay_corr < last.ay_corr {
                let at = self.maximise(&ub, &tb, span, |q| q.ay_corr);
                assert!(at.stable(), "{at:?}");
                corr_peak = Some(at);
            }
            match corr_peak {
                Some(at) if vf_peak.is_some() || pn.z[4] > 0.6 => return peak(at, vf_peak),
                None => assert!(pn.z[4] < 0.6, "no limit up to δ = 0.6 rad"),
                _ => {}
            }
            branch.push((un, tn, pn));
            h = (h * 1.5).min(0.05);
        }
        panic!("no limit found");
    }
}

fn qss_at(p: Params, ax: f64, v: f64, gz: f64) -> RunResult {
    let mut model = SingleTrack::new(p);
    let target = Target {
        gz_mps2: gz,
        mu: 1.0,
        v_mps: v,
        ax_mps2: ax,
    };
    let settings = ManeuverSettings {
        dt_s: DT_S,
        ..ManeuverSettings::default()
    };
    let r = maneuver::run_target(
        &mut model,
        &target,
        &settings,
        &DriveSettings::default(),
        None,
        None,
    );
    if std::env::var("ORACLE_DEBUG").is_ok() {
        eprintln!("{:?}", r.limit);
    }
    r
}

/// Compares the driver with the oracle at every a_x; returns the worst relative error.
fn compare(p: Params, axs: &[f64], kind: LimitKind, status: Status) -> f64 {
    compare_at(p, axs, kind, status, SPEED_MPS, G_MPS2, REL_TOL)
}

/// [`compare`] at speed `v` and apparent vertical acceleration `gz`, within `tol`.
fn compare_at(
    p: Params,
    axs: &[f64],
    kind: LimitKind,
    status: Status,
    v: f64,
    gz: f64,
    tol: f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    let mut failures = Vec::new();
    for &ax in axs {
        let limit = Oracle::at(p, ax, v, gz).limit();
        assert_eq!(limit.kind, kind, "a_x {ax}: {limit:?}");
        let r = qss_at(p, ax, v, gz);
        let got = r.ay_corr_mps2.unwrap_or(f64::NAN);
        let want = limit.at.ay_corr;
        let err = (got - want) / want;
        eprintln!(
            "a_x {ax:5.1}: oracle {want:.9} ({:?}, δ {:.9}, β {:.6}, at a_y cosβ peak {:?}) \
             qss {got:.6} ({:?}/{:?}, β {:.6}) err {:+.3} %",
            limit.kind,
            limit.at.z[4],
            limit.at.beta,
            limit.ay_corr_at_vf_peak,
            r.status,
            r.stop_reason,
            r.beta_rad.unwrap_or(f64::NAN),
            100.0 * err,
        );
        if std::env::var_os("GGGV_TEST_HOLDS").is_some() {
            if let Some(l) = &r.limit {
                eprintln!("   bracket {:?} fold {:?}", l.bracket_rad, l.fold);
                for h in &l.holds {
                    eprintln!(
                        "   δ {:.7} {:?} {:.5} held {:.1}",
                        h.delta_rad, h.verdict, h.ay_vf_mps2, h.held_s
                    );
                }
            }
        }
        worst = worst.max(err.abs());
        if r.status != status || err.is_nan() || err.abs() >= tol {
            failures.push((ax, r.status, err));
        }
    }
    assert!(
        failures.is_empty(),
        "failed (a_x, status, rel err): {failures:?}"
    );
    worst
}

#[test]
fn understeer_limits_match_the_oracle() {
    compare(
        UNDERSTEER,
        &[-4.0, -2.0, 0.0, 1.5, 3.0],
        LimitKind::Peak,
        Status::Understeer,
    );
}

/// The ramp alone runs past the fold (on 7862e50, before the stability search: 3.3–5.8 %
/// above the oracle at every a_x, and +15–23 % at a ramp of 0.03 m/s³, because the car leaves
/// the fold slowly and the yaw-error-rate test sees it only once it spins); the stability
/// search's held-steering tests bring it within 0.2 %.
#[test]
fn oversteer_limits_match_the_oracle() {
    compare(
        OVERSTEER,
        &[-6.0, -4.0, -2.0, 0.0, 2.0, 4.0],
        LimitKind::Fold,
        Status::Oversteer,
    );
}

/// The planner grid's corner (planner-grid issue): v = 90 m/s and g̃ = 30 m/s², three times
/// the load, at the speed where drag is 3.2 kN. The understeering car's peaks are within the
/// same 0.2 % of the oracle (under braking the wheel torque there crosses zero along the
/// branch, which the oracle's continuation does not follow: a_x ≥ 0 only).
#[test]
fn understeer_limits_match_the_oracle_at_90_mps_and_30_mps2() {
    compare_at(
        UNDERSTEER,
        &[0.0, 1.5, 3.0],
        LimitKind::Peak,
        Status::Understeer,
        90.0,
        30.0,
        REL_TOL,
    );
}

/// The oversteering car there: the branch is so steep near its fold (at a_x = 0 a_y cosβ
/// climbs from 9.28 to 9.85 m/s² over the last 1e-5 rad of δ, 0.6 % of it) that holds near
/// it stay undecided for 30 s, and the best steady hold lies 4.4–5.8 % below the oracle's
/// fold (7.14, 9.85 and 9.83 m/s² at a_x = −6, 0 and 4). The result is the fold fitted
/// through the steady holds, which lies about 6 % above the best of them: with
/// `search.fold_max_share` = 0.04 it was refused and the best hold reported (4.4–5.8 % low);
/// with 0.08 it is taken (+0.23 … +0.27 %).
#[test]
fn oversteer_limits_match_the_oracle_at_90_mps_and_30_mps2() {
    compare_at(
        OVERSTEER,
        &[-6.0, 0.0, 4.0],
        LimitKind::Fold,
        Status::Oversteer,
        90.0,
        30.0,
        CORNER_FOLD_REL_TOL,
    );
}

/// (time in the hold [s], (v_x, v_y, r), total torque [N·m]).
type HoldSample = (f64, Vector3<f64>, f64);

/// The car `p` at `ax` with δ held and an independent PI speed loop (the driver's gains,
/// no driver code): it starts in straight running (the oracle's torque), δ ramps to 97 % of
/// `delta` in 20 s and to `delta` in another 20 s, then is held for `hold_s`. Returns the
/// samples of the hold, and when the car left (|r − r_ref| > 20 % |r_ref|), if it did.
fn hold(p: Params, ax: f64, delta: f64, hold_s: f64, r_ref: f64) -> (Vec<HoldSample>, Option<f64>) {
    let oracle = Oracle::new(p, ax);
    let s = oracle.scale();
    let straight = oracle
        .correct(
            &V5::new(SPEED_MPS, 0.0, 0.0, 0.0, 0.0).component_div(&s),
            &V5::new(0.0, 0.0, 0.0, 0.0, 1.0),
            0.0,
        )
        .unwrap()
        .component_mul(&s);
    let settings = ManeuverSettings::default();
    let (kp, ki) = (settings.speed.kp_nm_per_mps, settings.speed.ki_nm_per_m);
    let mut model = SingleTrack::new(p);
    let mut integral = 0.0;
    let n_ramp = (20.0 / DT_S) as usize;
    let n_hold = (hold_s / DT_S) as usize;
    let mut trace = Vec::with_capacity(n_hold);
    for i in 0..2 * n_ramp + n_hold {
        let d = if i < n_ramp {
            0.97 * delta * i as f64 / n_ramp as f64
        } else if i < 2 * n_ramp {
            delta * (0.97 + 0.03 * (i - n_ramp) as f64 / n_ramp as f64)
        } else {
            delta
        };
        let x = model.state;
        let e = SPEED_MPS - x[0].hypot(x[1]);
        integral += e * DT_S;
        let torque = straight[3] + kp * e + ki * integral;
        if i >= 2 * n_ramp {
            let t = (i - 2 * n_ramp) as f64 * DT_S;
            if !x.iter().all(|v| v.is_finite()) || (x[2] - r_ref).abs() > 0.2 * r_ref.abs() {
                return (trace, Some(t));
            }
            trace.push((t, x, torque));
        }
        model.set_inputs(&Inputs {
            steering_rad: d,
            wheel_torque_nm: oracle.drive.split(torque),
            ext_force_x_n: -p.mass_kg * ax,
            ext_force_z_n: 0.0,
        });
        model.step(DT_S);
    }
    (trace, None)
}

/// The oracle's fold is real: just below it the car with held steering settles on the
/// oracle's (stable) steady state, just above it there is none and the car leaves.
#[test]
fn held_steering_confirms_the_oversteer_fold() {
    for ax in [-4.0, 0.0, 2.0] {
        let oracle = Oracle::new(OVERSTEER, ax);
        let limit = oracle.limit();
        assert_eq!(limit.kind, LimitKind::Fold);
        let fold = limit.at.z;
        let (below, left) = hold(OVERSTEER, ax, fold[4] * (1.0 - 1e-3), 60.0, fold[2]);
        assert_eq!(left, None, "a_x {ax}: left below the fold");
        let (_, end, torque) = *below.last().unwrap();
        let at = |t: f64| below[(t / DT_S) as usize].1;
        let (d1, d2) = ((at(50.0) - at(40.0)).amax(), (end - at(50.0)).amax());
        assert!(
            d2 < 1e-4 && d2 < 0.5 * d1,
            "a_x {ax}: not settling below the fold ({d1:e}, {d2:e})"
        );
        // The end state is the oracle's steady state at that δ, stable, and the car
        // approaches it at the rate of J_red's slow eigenvalue (J_red holds the speed
        // ideally, the PI loop only nearly: 5–8 % slower here).
        let s = oracle.scale();
        let z = V5::new(end[0], end[1], end[2], torque, fold[4] * (1.0 - 1e-3));
        let e_delta = V5::new(0.0, 0.0, 0.0, 0.0, 1.0);
        let u = oracle
            .correct(&z.component_div(&s), &e_delta, z[4] / s[4])
            .unwrap();
        let steady = oracle.point(&u);
        let gap = (steady.z - z).component_div(&s).amax();
        assert!(steady.stable() && gap < 1e-4, "a_x {ax}: {steady:?} vs {z}");
        let slow = 0.5 * (steady.trace + (steady.trace.powi(2) - 4.0 * steady.det).sqrt());
        let observed = (d2 / d1).ln() / 10.0;
        assert!(
            (observed - slow).abs() < 0.15 * slow.abs(),
            "a_x {ax}: decay {observed} vs the oracle's eigenvalue {slow}"
        );
        let (_, left) = hold(OVERSTEER, ax, fold[4] * (1.0 + 1e-3), 60.0, fold[2]);
        eprintln!(
            "a_x {ax}: δ_fold {:.9}, r_fold {:.6}; at −0.1 %: r {:.6} (last 10 s drift \
             {d2:.1e}, gap to the oracle {gap:.1e}, decay {observed:.4}/s vs eigenvalue \
             {slow:.4}/s); at +0.1 %: left after {left:?} s",
            fold[4], fold[2], end[2]
        );
        assert!(left.is_some(), "a_x {ax}: stayed above the fold");
    }
}

/// The oracle does not depend on its finite-difference step.
#[test]
fn the_oracle_is_converged() {
    for (p, ax) in [(UNDERSTEER, 0.0), (OVERSTEER, -4.0)] {
        let a = Oracle::new(p, ax).limit().at.ay_corr;
        let b = Oracle {
            fd: 4e-5,
            ..Oracle::new(p, ax)
        }
        .limit()
        .at
        .ay_corr;
        eprintln!(
            "a_x {ax}: {a:.12} vs {b:.12} (rel {:.1e})",
            (a - b).abs() / a
        );
        assert!((a - b).abs() < 1e-9 * a, "{a} vs {b}");
    }
}

/// The oracle's understeer peak is a stable steady state: held there, the car settles on it.
#[test]
fn held_steering_at_the_understeer_peak_settles_on_the_oracle() {
    for ax in [-4.0, 3.0] {
        let limit = Oracle::new(UNDERSTEER, ax).limit();
        assert_eq!(limit.kind, LimitKind::Peak);
        let peak = limit.at.z;
        let (trace, left) = hold(UNDERSTEER, ax, peak[4], 60.0, peak[2]);
        assert_eq!(left, None, "a_x {ax}: left the peak");
        let (_, end, torque) = *trace.last().unwrap();
        let z = V5::new(end[0], end[1], end[2], torque, peak[4]);
        let gap = (z - peak).component_div(&Oracle::new(UNDERSTEER, ax).scale());
        eprintln!(
            "a_x {ax}: held at δ {:.9}: gap to the oracle {:.1e}",
            peak[4],
            gap.amax()
        );
        assert!(gap.amax() < 1e-6, "a_x {ax}: {z} vs {peak}");
    }
}
