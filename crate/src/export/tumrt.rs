//! The polar NPY set of the TUM 3-D racing-line planners (`GGManager` in
//! `TUMRT/online_3D_racing_line_planning` and `TUMRT/sampling_based_3D_local_planning`).
//!
//! Two folders, [`VELOCITY_DIR`] (a_y = [`RunResult::ay_corr_mps2`](crate::maneuver::RunResult),
//! orthogonal to the velocity) and [`VEHICLE_DIR`] (a_y = `ay_body_mps2`, body axes), each with
//! the [`FILES`]: all `<f8`, C order,
//!
//! | file | shape | content |
//! |---|---|---|
//! | `v_list.npy` | (N_V,) | the grid's speeds [m/s] |
//! | `g_list.npy` | (N_g,) | the grid's g̃ [m/s²] |
//! | `alpha_list.npy` | (N_α,) | α = atan2(a_x, a_y) \[rad\], `linspace(−π, π, 250)` |
//! | `rho.npy` | (N_V, N_g, N_α) | boundary radius ρ(α) = hypot(a_x, a_y) [m/s²] |
//! | `gg_exponent.npy` | (N_V, N_g) | diamond exponent p ∈ [1, 2] |
//! | `ax_min.npy` | (N_V, N_g) | diamond braking limit a_x,min < 0 [m/s²] |
//! | `ax_max.npy` | (N_V, N_g) | diamond engine cap a_x,max ≥ 0 [m/s²] |
//! | `ay_max.npy` | (N_V, N_g) | diamond lateral limit a_y,max > 0 [m/s²] |
//!
//! a_x is the commanded (emulated) a_x in both frames, as the paper's side-slip correction
//! treats it; only a_y differs between the folders.
//!
//! # From the Cartesian QSS result to ρ(α)
//!
//! For each (v, g̃) slice, the feasible runs (understeer or oversteer) give points
//! (a_x,i, a_y,i ≥ 0), sorted by a_x; infeasible and failed runs are left out, so the envelope
//! joins their feasible neighbours. The envelope is the polygon
//!
//! ```text
//! (a_x,1, 0) → (a_x,1, a_y,1) → … → (a_x,n, a_y,n) → (a_x,n, 0) → mirror image in −a_y → back
//! ```
//!
//! i.e. the points joined in a_x order by straight lines, **closed to a_y = 0 at the ends of the
//! feasible a_x range** (the QSS result says nothing beyond the last feasible a_x, so the
//! boundary there is the vertical edge down to the a_x axis), and mirrored to −a_y.
//! ρ(α) is the distance from the origin to this polygon along the ray at α
//! (the ray's point is (a_x, a_y) = ρ·(sin α, cos α)). It is computed exactly for the polygon,
//! not by interpolating ρ linearly between the points' angles: along a straight edge ρ is
//! convex in α, so that would bulge outwards past the edges and over-state the grip.
//!
//! When the origin is strictly inside and the upper boundary a_y(a_x) is concave (as a
//! friction-limited envelope is), the polygon is star-shaped about the origin and every ray
//! crosses it once. For any other shape the ray may cross it several times: ρ(α) is then the
//! **first** crossing, i.e. ρ describes the largest region that is star-shaped about the
//! origin and contained in the envelope. This only ever under-states the grip, which is the
//! safe side for a planner.
//!
//! The origin must not be outside: each slice needs a feasible braking point (a_x < 0),
//! a feasible point at a_x ≥ 0 (the car can hold its speed) and a_y > 0 at a_x = 0
//! (interpolated). A slice whose largest feasible a_x is exactly 0 (a car at its top speed)
//! has the origin **on** the boundary: ρ(α) is then 0 for every α that points into a_x > 0
//! (0 < α < π), which is what the car can do; the diamond's a_x,max becomes 0 there. Any
//! other slice (no feasible point, no braking point, no point at a_x ≥ 0, a_y = 0 at
//! a_x = 0) is refused with an [`Error`] naming the slice.
//!
//! # The diamond fit
//!
//! See [`fit_diamond`].
//!
//! # What the loader needs
//!
//! `GGManager` prepends v = 0 and g̃ = 0 itself and interpolates ρ linearly over (v, g̃, α), so
//! both lists must be finite, start above 0 and increase strictly. It builds the g̃ = 0 row
//! from the second g̃ (`rho_list[0, 1]`), so a set needs at least two g̃ values, and gggv also
//! asks for at least two speeds (a g-g-g-v set needs a v axis to interpolate over). Grids
//! that break any of this are refused with an [`Error`] saying what is allowed.

use std::f64::consts::{FRAC_PI_2, PI};

use super::npy::f64_array;
use super::slices::{self, Frame};
use crate::error::{Error, Result};
use crate::num::linspace;
use crate::sweep::SweepResult;

/// Folder of the velocity-frame set, relative to the export folder.
pub const VELOCITY_DIR: &str = "tumrt/velocity_frame";
/// Folder of the vehicle-frame set, relative to the export folder.
pub const VEHICLE_DIR: &str = "tumrt/vehicle_frame";
/// The files of each folder, in the order they are written.
pub const FILES: [&str; 8] = [
    "v_list.npy",
    "g_list.npy",
    "alpha_list.npy",
    "rho.npy",
    "gg_exponent.npy",
    "ax_min.npy",
    "ax_max.npy",
    "ay_max.npy",
];
/// Number of polar angles N_α, as the published generator (`linspace(−π, π, 250)`).
pub const N_ALPHA: usize = 250;
/// Number of angles in [−π/2, π/2] at which the diamond must stay inside ρ, as the
/// published fit.
pub const N_FIT: usize = 200;

/// The polar angles α of `alpha_list.npy` \[rad\]: `numpy.linspace(−π, π, 250)`, bit for bit.
pub fn alpha_list() -> Vec<f64> {
    linspace(-PI, PI, N_ALPHA)
}

/// The angles of the diamond fit \[rad\]: `numpy.linspace(−π/2, π/2, 200)`.
pub fn fit_angles() -> Vec<f64> {
    linspace(-FRAC_PI_2, FRAC_PI_2, N_FIT)
}

/// `numpy.interp(x, xp, fp)`: linear interpolation over increasing `xp`, held constant
/// outside it. This is how the planners' fit reads ρ between the `alpha_list` angles.
pub fn interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    let n = xp.len();
    if n == 0 {
        return f64::NAN;
    }
    if x <= xp[0] {
        return fp[0];
    }
    if x >= xp[n - 1] {
        return fp[n - 1];
    }
    // First index with xp[k] > x; then xp[k − 1] <= x < xp[k].
    let k = xp.partition_point(|&v| v <= x);
    let (x0, x1, f0, f1) = (xp[k - 1], xp[k], fp[k - 1], fp[k]);
    let slope = (f1 - f0) / (x1 - x0);
    slope * (x - x0) + f0
}

/// The g-g envelope of one slice as the closed polygon described in the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct Envelope {
    /// The feasible a_x [m/s²], increasing; the first and last are the ends of the polygon.
    ax: Vec<f64>,
    /// |a_y| at each a_x [m/s²].
    ay: Vec<f64>,
    /// a_y at a_x = 0 [m/s²], interpolated.
    ay0: f64,
}

impl Envelope {
    /// Builds the envelope from feasible points (a_x, a_y) [m/s²] (any order, a_y ≥ 0).
    /// On failure returns what is missing, for the caller's error message.
    pub fn new(points: &[(f64, f64)]) -> std::result::Result<Self, &'static str> {
        let mut pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| (x, if y > 0.0 { y } else { 0.0 }))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
            return Err("it has no feasible run");
        };
        if first.0 >= 0.0 {
            return Err("it has no feasible braking run (a_x < 0)");
        }
        if last.0 < 0.0 {
            return Err("it has no feasible run at a_x >= 0 (the car cannot hold this speed)");
        }
        // a_y at a_x = 0 on the polygon: the point at 0, or the chord across it.
        let k = pts.partition_point(|p| p.0 < 0.0);
        let ay0 = if pts[k].0 == 0.0 {
            pts[k].1
        } else {
            let ((x0, y0), (x1, y1)) = (pts[k - 1], pts[k]);
            y0 + (0.0 - x0) * (y1 - y0) / (x1 - x0)
        };
        if ay0 <= 0.0 || !ay0.is_finite() {
            return Err("its envelope has a_y = 0 at a_x = 0 (the origin is on its boundary)");
        }
        Ok(Self {
            ax: pts.iter().map(|p| p.0).collect(),
            ay: pts.iter().map(|p| p.1).collect(),
            ay0,
        })
    }

    /// a_y of the envelope at a_x = 0 [m/s²].
    pub fn ay_at_zero(&self) -> f64 {
        self.ay0
    }

    /// ρ(α) [m/s²]: the distance from the origin to the polygon along α \[rad\] (first
    /// crossing). Symmetric in a_y: ρ(α) = ρ(π − α).
    pub fn rho(&self, alpha: f64) -> f64 {
        // The mirror image in −a_y maps α to π − α (or −π − α): work in a_y >= 0.
        let a = if alpha > FRAC_PI_2 {
            PI - alpha
        } else if alpha < -FRAC_PI_2 {
            -PI - alpha
        } else {
            alpha
        };
        let (s, c) = (libm::sin(a), libm::cos(a));
        if s == 0.0 {
            return self.ay0;
        }
        // Walk away from a_x = 0 along the upper boundary on the ray's side. On the ray,
        // t = a_x / s, and the ray is outside where t·c > a_y: g = (a_x / s)·c − a_y changes
        // sign at the crossing (g is linear along each edge).
        let (mut px, mut py, mut pg) = (0.0, self.ay0, -self.ay0);
        let mut visit = |x: f64, y: f64| -> Option<f64> {
            let g = x / s * c - y;
            if g > 0.0 {
                let lam = pg / (pg - g);
                return Some(libm::hypot(px + lam * (x - px), py + lam * (y - py)));
            }
            (px, py, pg) = (x, y, g);
            None
        };
        let n = self.ax.len();
        let crossing = if s > 0.0 {
            (0..n)
                .filter(|&i| self.ax[i] > 0.0)
                .find_map(|i| visit(self.ax[i], self.ay[i]))
        } else {
            (0..n)
                .rev()
                .filter(|&i| self.ax[i] < 0.0)
                .find_map(|i| visit(self.ax[i], self.ay[i]))
        };
        crossing.unwrap_or_else(|| {
            // No crossing of the upper boundary: the ray leaves through the vertical edge at
            // the end of the feasible a_x range.
            let xe = if s > 0.0 { self.ax[n - 1] } else { self.ax[0] };
            libm::hypot(xe, xe / s * c)
        })
    }
}

/// The diamond under-approximation of one slice (the four scalars per (v, g̃) of the set).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diamond {
    /// Exponent p ∈ [1, 2].
    pub gg_exponent: f64,
    /// Braking limit a_x,min ≤ 0 [m/s²]; scales the diamond on both sides.
    pub ax_min_mps2: f64,
    /// Engine cap a_x,max ≥ 0 [m/s²]; cuts the accelerating side only.
    pub ax_max_mps2: f64,
    /// Lateral limit a_y,max ≥ 0 [m/s²].
    pub ay_max_mps2: f64,
}

impl Diamond {
    /// ρ_d(α) [m/s²] by the planners' formula: a_y = (|a_x,min|^p / (tan^p|α| +
    /// (|a_x,min|/a_y,max)^p))^(1/p), a_x = a_y·tan|α|, ρ_d = √(a_x² + a_y²), and for α > 0
    /// at most a_x,max / sin α. A degenerate diamond (a limit of 0) has ρ_d = 0.
    pub fn radius(&self, alpha: f64) -> f64 {
        let p = self.gg_exponent;
        let a = self.ax_min_mps2.abs();
        let y = self.ay_max_mps2;
        if a <= 0.0 || y <= 0.0 {
            return 0.0;
        }
        let t = libm::tan(alpha.abs());
        let ay = libm::pow(
            libm::pow(a, p) / (libm::pow(t, p) + libm::pow(a / y, p)),
            1.0 / p,
        );
        let ax = ay * t;
        let r = libm::sqrt(ax * ax + ay * ay);
        if alpha > 0.0 {
            let cap = self.ax_max_mps2 / libm::sin(alpha);
            if cap < r {
                return cap;
            }
        }
        r
    }
}

/// Relative margin kept below ρ so that rounding in any evaluation of the diamond formula
/// (the planners', or [`Diamond::radius`]) cannot step over ρ.
const FIT_MARGIN: f64 = 1e-12;

/// The fit problem: ρ at the [`N_FIT`] angles and the bounds.
struct Problem {
    /// |sin α_j|.
    s: Vec<f64>,
    /// cos α_j (≥ 0).
    c: Vec<f64>,
    /// Whether α_j > 0 (the engine cap applies).
    acc: Vec<bool>,
    /// ρ(α_j) interpolated over `alpha_list` [m/s²].
    rho: Vec<f64>,
    /// ρ(α_j)·sin α_j: the largest a_x,max that keeps the capped radius inside at α_j.
    cap_at: Vec<f64>,
    /// Bounds: |a_x,min| ≤ ρ(−π/2), a_x,max ≤ ρ(π/2), a_y,max ≤ ρ(0) [m/s²].
    a_hi: f64,
    x_hi: f64,
    y_hi: f64,
}

/// The powers of one exponent p: |s_j|^p, c_j^p and ρ_j^−p.
struct Powers {
    p: f64,
    s: Vec<f64>,
    c: Vec<f64>,
    r: Vec<f64>,
}

impl Problem {
    fn powers(&self, p: f64) -> Powers {
        Powers {
            p,
            s: self.s.iter().map(|&v| libm::pow(v, p)).collect(),
            c: self.c.iter().map(|&v| libm::pow(v, p)).collect(),
            r: self.rho.iter().map(|&v| libm::pow(v, -p)).collect(),
        }
    }

    /// Inside the tire diamond at α_j ⇔ r_j(A, Y) ≤ ρ_j ⇔ |s_j|^p A^−p + c_j^p Y^−p ≥ ρ_j^−p
    /// (`ia` = A^−p, `iy` = Y^−p): no root needed.
    fn q(pw: &Powers, j: usize, ia: f64, iy: f64) -> f64 {
        pw.s[j] * ia + pw.c[j] * iy
    }

    /// Whether the tire diamond (A, Y) stays inside ρ on the braking side (α ≤ 0).
    fn braking_ok(&self, pw: &Powers, ia: f64, iy: f64) -> bool {
        (0..self.s.len())
            .filter(|&j| !self.acc[j])
            .all(|j| Self::q(pw, j, ia, iy) >= pw.r[j])
    }

    /// The largest engine cap a_x,max for the tire diamond (A, Y): where the tire diamond
    /// pokes out of ρ on the accelerating side, the cap must pull it in (X ≤ ρ_j sin α_j).
    fn best_cap(&self, pw: &Powers, ia: f64, iy: f64) -> f64 {
        let mut x = self.x_hi;
        for j in 0..self.s.len() {
            if self.acc[j] && Self::q(pw, j, ia, iy) < pw.r[j] && self.cap_at[j] < x {
                x = self.cap_at[j];
            }
        }
        x
    }

    /// Whether the full diamond (A, Y, cap X) stays inside ρ at every angle.
    fn all_ok(&self, pw: &Powers, ia: f64, iy: f64, x: f64) -> bool {
        (0..self.s.len())
            .all(|j| Self::q(pw, j, ia, iy) >= pw.r[j] || (self.acc[j] && x <= self.cap_at[j]))
    }

    /// Σ ρ_d(α_j)² [m²/s⁴] of the diamond (A, Y, cap X).
    fn objective(&self, pw: &Powers, ia: f64, iy: f64, x: f64) -> f64 {
        let mut sum = 0.0;
        for j in 0..self.s.len() {
            let mut r2 = libm::pow(Self::q(pw, j, ia, iy), -2.0 / pw.p);
            if self.acc[j] {
                let cap = x / self.s[j];
                if cap * cap < r2 {
                    r2 = cap * cap;
                }
            }
            sum += r2;
        }
        sum
    }

    /// Objective of the normalised point u = (p, A/A_hi, Y/Y_hi) with the best cap, or −∞
    /// where the braking side is violated.
    fn value(&self, pw: &Powers, u: [f64; 3]) -> f64 {
        let ia = libm::pow(u[1] * self.a_hi, -pw.p);
        let iy = libm::pow(u[2] * self.y_hi, -pw.p);
        if !self.braking_ok(pw, ia, iy) {
            return f64::NEG_INFINITY;
        }
        self.objective(pw, ia, iy, self.best_cap(pw, ia, iy))
    }

    /// Compass search from `u`: poll ± one step per coordinate, move on the first
    /// improvement, halve the steps when none improves.
    fn compass(&self, mut u: [f64; 3], mut best: f64) -> ([f64; 3], f64) {
        const LO: [f64; 3] = [1.0, 1e-6, 1e-6];
        const HI: [f64; 3] = [2.0, 1.0, 1.0];
        let mut step = [0.1, 1.0 / 12.0, 1.0 / 12.0];
        let mut pw = self.powers(u[0]);
        let mut halvings = 0;
        let mut evals = 0;
        while halvings < 34 && evals < 4000 {
            let mut moved = false;
            'poll: for d in 0..3 {
                for sign in [1.0, -1.0] {
                    let mut cand = u;
                    cand[d] = (u[d] + sign * step[d]).clamp(LO[d], HI[d]);
                    if cand[d] == u[d] {
                        continue;
                    }
                    let cand_pw = (d == 0).then(|| self.powers(cand[0]));
                    let f = self.value(cand_pw.as_ref().unwrap_or(&pw), cand);
                    evals += 1;
                    if f > best {
                        u = cand;
                        best = f;
                        if let Some(c) = cand_pw {
                            pw = c;
                        }
                        moved = true;
                        break 'poll;
                    }
                }
            }
            if !moved {
                step = step.map(|s| s / 2.0);
                halvings += 1;
            }
        }
        (u, best)
    }

    /// Raises one limit as far as the diamond stays inside ρ (bisection), the others fixed.
    fn push(&self, pw: &Powers, lim: [f64; 3], which: usize) -> [f64; 3] {
        let ok =
            |l: [f64; 3]| self.all_ok(pw, libm::pow(l[0], -pw.p), libm::pow(l[1], -pw.p), l[2]);
        let hi_bound = [self.a_hi, self.y_hi, self.x_hi][which];
        let mut top = lim;
        top[which] = hi_bound;
        if ok(top) {
            return top;
        }
        let (mut lo, mut hi) = (lim[which], hi_bound);
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let mut l = lim;
            l[which] = mid;
            if ok(l) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut out = lim;
        out[which] = lo;
        out
    }
}

/// Fits the diamond to ρ given at `alpha_list` (the planners' problem): maximise
/// Σ ρ_d(α_j)² over the [`N_FIT`] angles α_j of [`fit_angles`], subject to ρ_d(α_j) ≤ ρ(α_j)
/// with ρ interpolated linearly over `alpha_list` ([`interp`]), p ∈ [1, 2],
/// |a_x,min| ∈ [0, ρ(−π/2)], a_x,max ∈ [0, ρ(π/2)], a_y,max ∈ [0, ρ(0)].
///
/// The method is deterministic and needs no solver:
///
/// 1. **The cap in closed form.** a_x,max only caps the accelerating side, and the
///    objective grows with it. For a given tire diamond (p, A = |a_x,min|, Y = a_y,max) the
///    best cap is therefore the largest feasible one: X* = min(ρ(π/2), min ρ_j sin α_j over
///    the angles α_j > 0 where the tire diamond pokes out of ρ). What is left is a search over
///    (p, A, Y), where the braking side (α ≤ 0, no cap there) is a hard constraint, checked in
///    p-th powers without roots: |sin α|^p A^−p + cos^p α Y^−p ≥ ρ^−p.
/// 2. **Coarse grid.** p ∈ {1.0, 1.1, …, 2.0} × A ∈ {1/12, …, 12/12}·ρ(−π/2) ×
///    Y ∈ {1/12, …, 12/12}·ρ(0); the three best feasible points are kept.
/// 3. **Refinement.** A compass search from each of them (poll ±step in p, A, Y, move on the
///    first improvement, halve the steps when none improves; 34 halvings or 4000
///    evaluations).
/// 4. **Tightening.** With the best (p, A, Y, X*), each limit in turn (A, Y, X, twice) is
///    raised by bisection as far as the whole diamond stays inside ρ; each raise keeps the
///    constraint and never lowers the objective. The diamond then touches ρ: A is stopped
///    either by a constraint or by its bound ρ(−π/2), where it touches at α = −π/2.
/// 5. **Margin.** The three limits are scaled by 1 − 10⁻¹² (ρ_d scales with them), and by
///    more if the planners' own formula ([`Diamond::radius`]) still finds a violation, so
///    rounding cannot put ρ_d above ρ.
///
/// If no diamond with positive limits fits (ρ = 0 somewhere on the braking side), the result
/// is the degenerate diamond p = 1, a_x,min = a_x,max = a_y,max = 0 (ρ_d = 0).
pub fn fit_diamond(alpha_list: &[f64], rho: &[f64]) -> Diamond {
    let angles = fit_angles();
    let rho_j: Vec<f64> = angles.iter().map(|&a| interp(a, alpha_list, rho)).collect();
    let problem = Problem {
        s: angles.iter().map(|&a| libm::fabs(libm::sin(a))).collect(),
        c: angles.iter().map(|&a| libm::cos(a)).collect(),
        acc: angles.iter().map(|&a| a > 0.0).collect(),
        cap_at: angles
            .iter()
            .zip(&rho_j)
            .map(|(&a, &r)| if a > 0.0 { r * libm::sin(a) } else { 0.0 })
            .collect(),
        rho: rho_j,
        a_hi: interp(-FRAC_PI_2, alpha_list, rho),
        x_hi: interp(FRAC_PI_2, alpha_list, rho),
        y_hi: interp(0.0, alpha_list, rho),
    };
    let degenerate = Diamond {
        gg_exponent: 1.0,
        ax_min_mps2: 0.0,
        ax_max_mps2: 0.0,
        ay_max_mps2: 0.0,
    };
    let all_finite = problem.rho.iter().all(|r| r.is_finite() && *r >= 0.0);
    if !(all_finite && problem.a_hi > 0.0 && problem.y_hi > 0.0 && problem.x_hi >= 0.0) {
        return degenerate;
    }

    // 2. Coarse grid: keep the three best feasible points (ties: the first found).
    let mut top: Vec<([f64; 3], f64)> = Vec::with_capacity(4);
    for ip in 0..=10 {
        let p = 1.0 + ip as f64 / 10.0;
        let pw = problem.powers(p);
        for ia in 1..=12 {
            for iy in 1..=12 {
                let u = [p, ia as f64 / 12.0, iy as f64 / 12.0];
                let f = problem.value(&pw, u);
                if f == f64::NEG_INFINITY {
                    continue;
                }
                let at = top.partition_point(|(_, g)| *g >= f);
                if at < 3 {
                    top.insert(at, (u, f));
                    top.truncate(3);
                }
            }
        }
    }
    if top.is_empty() {
        return degenerate;
    }

    // 3. Refinement.
    let mut best = top[0];
    for &(u, f) in &top {
        let (v, g) = problem.compass(u, f);
        if g > best.1 {
            best = (v, g);
        }
    }

    // 4. Tightening: raise A, Y, X in turn (twice).
    let [p, ua, uy] = best.0;
    let pw = problem.powers(p);
    let (a, y) = (ua * problem.a_hi, uy * problem.y_hi);
    let x = problem.best_cap(&pw, libm::pow(a, -p), libm::pow(y, -p));
    let mut lim = [a, y, x];
    for _ in 0..2 {
        for which in 0..3 {
            lim = problem.push(&pw, lim, which);
        }
    }

    // 5. Margin, checked with the planners' formula.
    let scale = 1.0 - FIT_MARGIN;
    let mut d = Diamond {
        gg_exponent: p,
        ax_min_mps2: -(lim[0] * scale),
        ax_max_mps2: lim[2] * scale,
        ay_max_mps2: lim[1] * scale,
    };
    let worst = angles
        .iter()
        .zip(&problem.rho)
        .map(|(&a, &r)| {
            let rd = d.radius(a);
            if rd <= r {
                0.0
            } else if r > 0.0 {
                rd / r
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, |m: f64, v| if v > m { v } else { m });
    if worst > 1.0 {
        let k = if worst.is_finite() {
            scale / worst
        } else {
            0.0
        };
        d.ax_min_mps2 *= k;
        d.ax_max_mps2 *= k;
        d.ay_max_mps2 *= k;
    }
    d
}

/// One frame's polar set, as written to its folder.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarSet {
    /// Speeds [m/s], strictly increasing, > 0.
    pub v_list: Vec<f64>,
    /// g̃ [m/s²], strictly increasing, > 0.
    pub g_list: Vec<f64>,
    /// α \[rad\], [`alpha_list`].
    pub alpha_list: Vec<f64>,
    /// ρ [m/s²], shape (N_V, N_g, N_α), C order: index (i_v·N_g + i_g)·N_α + i_α.
    pub rho: Vec<f64>,
    /// The diamond of each slice, shape (N_V, N_g), C order: index i_v·N_g + i_g.
    pub diamonds: Vec<Diamond>,
}

impl PolarSet {
    /// The eight files of the set: (file name, bytes), in [`FILES`] order.
    pub fn to_npy(&self) -> Result<Vec<(&'static str, Vec<u8>)>> {
        let (nv, ng, na) = (self.v_list.len(), self.g_list.len(), self.alpha_list.len());
        let field = |f: fn(&Diamond) -> f64| self.diamonds.iter().map(f).collect::<Vec<_>>();
        let arrays: [(&'static str, Vec<usize>, Vec<f64>); 8] = [
            (FILES[0], vec![nv], self.v_list.clone()),
            (FILES[1], vec![ng], self.g_list.clone()),
            (FILES[2], vec![na], self.alpha_list.clone()),
            (FILES[3], vec![nv, ng, na], self.rho.clone()),
            (FILES[4], vec![nv, ng], field(|d| d.gg_exponent)),
            (FILES[5], vec![nv, ng], field(|d| d.ax_min_mps2)),
            (FILES[6], vec![nv, ng], field(|d| d.ax_max_mps2)),
            (FILES[7], vec![nv, ng], field(|d| d.ay_max_mps2)),
        ];
        arrays
            .into_iter()
            .map(|(name, shape, data)| Ok((name, f64_array(name, &shape, &data)?)))
            .collect()
    }
}

/// Checks that an axis can be a list of the set: ≥ 2 finite values, > 0, strictly increasing.
/// `why_two` says why one value is not enough.
fn check_list(name: &str, values: &[f64], what: &str, why_two: &str) -> Result<()> {
    let text = || {
        let v: Vec<String> = values.iter().map(|x| x.to_string()).collect();
        format!("[{}]", v.join(", "))
    };
    if values.len() < 2 {
        return Err(Error::invalid(
            name,
            text(),
            format!("the tumrt export needs at least 2 {what}: {why_two}"),
        ));
    }
    let ok =
        values.iter().all(|v| v.is_finite() && *v > 0.0) && values.windows(2).all(|w| w[0] < w[1]);
    if !ok {
        return Err(Error::invalid(
            name,
            text(),
            format!(
                "the tumrt export needs finite {what} > 0 in strictly increasing order \
                 (the planners' loader prepends 0 itself)"
            ),
        ));
    }
    Ok(())
}

/// The polar set of `result` in `frame`. Refuses (with an [`Error`] saying what is wrong and
/// what is allowed) grids with fewer than 2 speeds or g̃ values, values ≤ 0 or not strictly
/// increasing, and any slice whose envelope does not enclose the origin (module docs).
pub fn polar_set(result: &SweepResult, frame: Frame) -> Result<PolarSet> {
    let sl = slices::check(result)?;
    let g = &result.grid;
    check_list(
        "grid.v",
        &g.v,
        "speeds",
        "a g-g-g-v set needs a speed axis for the planners to interpolate over",
    )?;
    check_list(
        "grid.gz",
        &g.gz,
        "g̃ values",
        "the planners' loader builds its g̃ = 0 row from the second g̃ (rho_list[0, 1])",
    )?;
    let alpha = alpha_list();
    let (nv, ng) = (g.v.len(), g.gz.len());
    let mut rho = Vec::with_capacity(nv * ng * N_ALPHA);
    let mut diamonds = Vec::with_capacity(nv * ng);
    for i_v in 0..nv {
        for i_g in 0..ng {
            let points = slices::feasible_points(sl.slice(i_g, i_v), frame);
            let env = Envelope::new(&points).map_err(|why| {
                Error::invalid(
                    "tumrt slice",
                    format!(
                        "v = {} m/s, g̃ = {} m/s² ({} frame)",
                        g.v[i_v],
                        g.gz[i_g],
                        match frame {
                            Frame::Velocity => "velocity",
                            Frame::Vehicle => "vehicle",
                        }
                    ),
                    format!(
                        "{why}; every (v, g̃) needs feasible runs at some a_x < 0 and some \
                         a_x >= 0 with a_y > 0 at a_x = 0, so that its envelope encloses the \
                         origin (widen the a_x grid, or drop this v or g̃)"
                    ),
                )
            })?;
            let start = rho.len();
            rho.extend(alpha.iter().map(|&a| env.rho(a)));
            diamonds.push(fit_diamond(&alpha, &rho[start..]));
        }
    }
    Ok(PolarSet {
        v_list: g.v.clone(),
        g_list: g.gz.clone(),
        alpha_list: alpha,
        rho,
        diamonds,
    })
}

/// Both folders: (path relative to the export folder, bytes), velocity frame first.
pub(crate) fn files(result: &SweepResult) -> Result<Vec<(String, Vec<u8>)>> {
    let mut out = Vec::with_capacity(2 * FILES.len());
    for (dir, frame) in [
        (VELOCITY_DIR, Frame::Velocity),
        (VEHICLE_DIR, Frame::Vehicle),
    ] {
        for (name, bytes) in polar_set(result, frame)?.to_npy()? {
            out.push((format!("{dir}/{name}"), bytes));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The validation model's circle: radius 20 about a_x = −2 [m/s²].
    fn circle_points(ax: &[f64]) -> Vec<(f64, f64)> {
        ax.iter()
            .filter(|&&x| (x + 2.0).abs() <= 20.0)
            .map(|&x| (x, libm::sqrt(400.0 - (x + 2.0) * (x + 2.0))))
            .collect()
    }

    /// ρ of the circle itself along α: t² + 4t·sin α − 396 = 0.
    fn circle_rho(alpha: f64) -> f64 {
        let s = libm::sin(alpha);
        -2.0 * s + libm::sqrt(4.0 * s * s + 396.0)
    }

    /// The bound on |ρ − ρ_circle| for points exactly on the circle at `ax`: every point of
    /// the circle is within δ of the polygon (δ = the largest chord sagitta R(1 − cos(Δφ/2))
    /// or end gap), and for a convex polygon containing the disc of radius r_min about the
    /// origin a point at distance δ outside it is at most δ·ρ_max/r_min from it along the ray.
    fn circle_bound(ax: &[f64], r_min: f64) -> f64 {
        let pts = circle_points(ax);
        let phi: Vec<f64> = pts.iter().map(|(x, y)| libm::atan2(*y, x + 2.0)).collect();
        let mut delta: f64 = (pts[0].0 + 22.0).max(18.0 - pts[pts.len() - 1].0);
        for w in phi.windows(2) {
            delta = delta.max(20.0 * (1.0 - libm::cos((w[0] - w[1]).abs() / 2.0)));
        }
        delta * 22.0 / r_min
    }

    const FINE_AX: (f64, f64, usize) = (-21.999, 17.999, 400);

    fn fine_circle_rho() -> (Vec<f64>, Vec<f64>) {
        let ax = linspace(FINE_AX.0, FINE_AX.1, FINE_AX.2);
        let env = Envelope::new(&circle_points(&ax)).unwrap();
        let alpha = alpha_list();
        let rho = alpha.iter().map(|&a| env.rho(a)).collect();
        (alpha, rho)
    }

    #[test]
    fn alpha_list_is_numpy_linspace() {
        let a = alpha_list();
        assert_eq!(a.len(), 250);
        assert_eq!(a[0], -PI);
        assert_eq!(a[249], PI);
        // Values printed by numpy 2.4: np.linspace(-np.pi, np.pi, 250)[[1, 124]] and
        // np.linspace(-np.pi / 2, np.pi / 2, 200)[100].
        assert_eq!(a[1], -3.116358977657345);
        assert_eq!(a[124], -0.01261683796622437);
        let f = fit_angles();
        assert_eq!((f.len(), f[0], f[199]), (200, -FRAC_PI_2, FRAC_PI_2));
        assert_eq!(f[100], 0.007893448878366405);
    }

    #[test]
    fn interp_matches_numpy() {
        let xp = [0.0, 1.0, 3.0];
        let fp = [10.0, 20.0, 0.0];
        assert_eq!(interp(-1.0, &xp, &fp), 10.0);
        assert_eq!(interp(0.5, &xp, &fp), 15.0);
        assert_eq!(interp(1.0, &xp, &fp), 20.0);
        assert_eq!(interp(2.0, &xp, &fp), 10.0);
        assert_eq!(interp(5.0, &xp, &fp), 0.0);
    }

    #[test]
    fn envelope_of_a_square_is_exact() {
        // Points on a_y = 10 from a_x = −10 to 10: the polygon is the square |a_x|, |a_y| ≤ 10.
        let pts: Vec<(f64, f64)> = linspace(-10.0, 10.0, 5)
            .iter()
            .map(|&x| (x, 10.0))
            .collect();
        let env = Envelope::new(&pts).unwrap();
        assert_eq!(env.rho(0.0), 10.0);
        assert_eq!(env.rho(PI), 10.0);
        assert_eq!(env.rho(-PI), 10.0);
        assert!((env.rho(FRAC_PI_2) - 10.0).abs() < 1e-12);
        assert!((env.rho(-FRAC_PI_2) - 10.0).abs() < 1e-12);
        for a in [0.3, 0.7, 2.0, -0.4, -2.5] {
            let (s, c) = (libm::sin(a), libm::cos(a));
            let want = 10.0 / if s.abs() > c.abs() { s.abs() } else { c.abs() };
            assert!(
                (env.rho(a) - want).abs() < 1e-12,
                "α {a}: {} vs {want}",
                env.rho(a)
            );
        }
    }

    #[test]
    fn origin_on_the_accelerating_edge_gives_zero_towards_positive_ax() {
        let env = Envelope::new(&[(-10.0, 5.0), (0.0, 10.0)]).unwrap();
        assert_eq!(env.rho(0.0), 10.0);
        assert_eq!(env.rho(0.5), 0.0);
        assert_eq!(env.rho(FRAC_PI_2), 0.0);
        assert_eq!(env.rho(2.5), 0.0);
        assert!(env.rho(-0.5) > 0.0);
        let d = fit_diamond(
            &alpha_list(),
            &alpha_list().iter().map(|&a| env.rho(a)).collect::<Vec<_>>(),
        );
        assert_eq!(d.ax_max_mps2, 0.0);
        assert!(d.ax_min_mps2 < 0.0 && d.ay_max_mps2 > 0.0, "{d:?}");
    }

    #[test]
    fn envelopes_that_miss_the_origin_are_refused() {
        assert_eq!(Envelope::new(&[]), Err("it has no feasible run"));
        assert!(Envelope::new(&[(0.0, 5.0), (3.0, 4.0)])
            .unwrap_err()
            .contains("braking"));
        assert!(Envelope::new(&[(-3.0, 5.0), (-1.0, 4.0)])
            .unwrap_err()
            .contains("hold this speed"));
        assert!(Envelope::new(&[(-3.0, 5.0), (0.0, 0.0), (2.0, 3.0)])
            .unwrap_err()
            .contains("origin"));
    }

    #[test]
    fn first_crossing_for_a_notched_envelope() {
        // A deep notch at a_x = 5: the ray at α = atan2(10, 10) hits the notch's flank first.
        let env = Envelope::new(&[(-10.0, 10.0), (0.0, 10.0), (5.0, 1.0), (10.0, 10.0)]).unwrap();
        let r = env.rho(FRAC_PI_2 / 2.0);
        assert!(r < 10.0 * std::f64::consts::SQRT_2 - 1.0, "{r}");
        assert!(r > 0.0);
    }

    #[test]
    fn rho_of_a_finely_sampled_circle_is_the_circle() {
        let (alpha, rho) = fine_circle_rho();
        let r_min = 0.99 * rho.iter().fold(f64::INFINITY, |m, &r| m.min(r));
        let bound = circle_bound(&linspace(FINE_AX.0, FINE_AX.1, FINE_AX.2), r_min);
        assert!(bound < 0.03, "{bound}");
        let mut worst: f64 = 0.0;
        for (a, r) in alpha.iter().zip(&rho) {
            // Inscribed: chords and the a_y = 0 closures lie inside the disc.
            assert!(
                *r <= circle_rho(*a) + 1e-12,
                "α {a}: {r} vs {}",
                circle_rho(*a)
            );
            assert!(
                *r >= circle_rho(*a) - bound,
                "α {a}: {r} vs {}",
                circle_rho(*a)
            );
            worst = worst.max(circle_rho(*a) - r);
        }
        eprintln!("fine circle: max ρ error {worst}, bound {bound}");
        // Symmetric in a_y: ρ(α) = ρ(π − α).
        let env =
            Envelope::new(&circle_points(&linspace(FINE_AX.0, FINE_AX.1, FINE_AX.2))).unwrap();
        for a in linspace(-PI, PI, 101) {
            let m = if a >= 0.0 { PI - a } else { -PI - a };
            assert!((env.rho(a) - env.rho(m)).abs() < 1e-9, "α {a}");
        }
    }

    /// Σ ρ_d² at the fit angles.
    fn objective(d: &Diamond) -> f64 {
        fit_angles()
            .iter()
            .map(|&a| d.radius(a) * d.radius(a))
            .sum()
    }

    fn check_fit(alpha: &[f64], rho: &[f64], d: &Diamond) -> f64 {
        let mut worst: f64 = 0.0;
        for a in fit_angles() {
            let r = interp(a, alpha, rho);
            let rd = d.radius(a);
            assert!(rd <= r, "α {a}: ρ_d {rd} > ρ {r} ({d:?})");
            worst = worst.max(rd / r);
        }
        assert!((1.0..=2.0).contains(&d.gg_exponent));
        assert!(d.ax_min_mps2 <= 0.0 && -d.ax_min_mps2 <= interp(-FRAC_PI_2, alpha, rho));
        assert!(d.ax_max_mps2 >= 0.0 && d.ax_max_mps2 <= interp(FRAC_PI_2, alpha, rho));
        assert!(d.ay_max_mps2 >= 0.0 && d.ay_max_mps2 <= interp(0.0, alpha, rho));
        worst
    }

    #[test]
    fn diamond_fit_of_the_circle_is_feasible_tight_and_beats_a_dense_grid() {
        let (alpha, rho) = fine_circle_rho();
        let d = fit_diamond(&alpha, &rho);
        let worst = check_fit(&alpha, &rho, &d);
        assert!(
            worst > 1.0 - 1e-9,
            "the fit does not touch ρ: max ρ_d/ρ = {worst}"
        );
        let best = objective(&d);
        // A dense brute-force grid over (p, |a_x,min|, a_y,max) with the best cap each.
        let f = fit_angles();
        let rj: Vec<f64> = f.iter().map(|&a| interp(a, &alpha, &rho)).collect();
        let (a_hi, y_hi, x_hi) = (rj[0], interp(0.0, &alpha, &rho), rj[199]);
        let mut brute: f64 = 0.0;
        for ip in 0..=10 {
            for ia in 1..=32 {
                for iy in 1..=32 {
                    let mut c = Diamond {
                        gg_exponent: 1.0 + ip as f64 / 10.0,
                        ax_min_mps2: -a_hi * ia as f64 / 32.0,
                        ax_max_mps2: 0.0,
                        ay_max_mps2: y_hi * iy as f64 / 32.0,
                    };
                    // Tire diamond must be inside on the braking side.
                    if (0..100).any(|j| c.radius(f[j]) > rj[j]) {
                        continue;
                    }
                    c.ax_max_mps2 = x_hi;
                    for j in 100..200 {
                        if c.radius(f[j]) > rj[j] {
                            c.ax_max_mps2 = c.ax_max_mps2.min(rj[j] * libm::sin(f[j]));
                        }
                    }
                    brute = brute.max(objective(&c));
                }
            }
        }
        assert!(
            best >= brute * (1.0 - 1e-9),
            "fit {best} < dense grid {brute}"
        );
        eprintln!("circle fit {d:?}: Σρ_d² = {best}, dense grid {brute}, max ρ_d/ρ = {worst}");
    }

    #[test]
    fn diamond_fit_recovers_a_diamond() {
        let truth = Diamond {
            gg_exponent: 1.5,
            ax_min_mps2: -20.0,
            ax_max_mps2: 8.0,
            ay_max_mps2: 15.0,
        };
        // ρ of the diamond itself, mirrored (the diamond is symmetric in a_y).
        let alpha = alpha_list();
        let rho: Vec<f64> = alpha
            .iter()
            .map(|&a| {
                let b = if a > FRAC_PI_2 {
                    PI - a
                } else if a < -FRAC_PI_2 {
                    -PI - a
                } else {
                    a
                };
                truth.radius(b)
            })
            .collect();
        let d = fit_diamond(&alpha, &rho);
        check_fit(&alpha, &rho, &d);
        let (want, got) = (objective(&truth), objective(&d));
        // The truth itself pokes out of the interpolated ρ only by the chord error.
        assert!(got > want * 0.995, "{d:?}: {got} vs {want}");
        assert!((d.gg_exponent - 1.5).abs() < 0.1, "{d:?}");
        assert!((d.ax_min_mps2 + 20.0).abs() < 0.5, "{d:?}");
        assert!((d.ax_max_mps2 - 8.0).abs() < 0.2, "{d:?}");
        assert!((d.ay_max_mps2 - 15.0).abs() < 0.5, "{d:?}");
    }

    #[test]
    fn the_fit_is_deterministic() {
        let (alpha, rho) = fine_circle_rho();
        let a = fit_diamond(&alpha, &rho);
        let b = fit_diamond(&alpha, &rho);
        assert_eq!(a.gg_exponent.to_bits(), b.gg_exponent.to_bits());
        assert_eq!(a.ax_min_mps2.to_bits(), b.ax_min_mps2.to_bits());
        assert_eq!(a.ax_max_mps2.to_bits(), b.ax_max_mps2.to_bits());
        assert_eq!(a.ay_max_mps2.to_bits(), b.ay_max_mps2.to_bits());
    }

    #[test]
    fn a_zero_radius_on_the_braking_side_gives_the_degenerate_diamond() {
        let alpha = alpha_list();
        let rho: Vec<f64> = alpha
            .iter()
            .map(|&a| if a < -1.0 { 0.0 } else { 10.0 })
            .collect();
        let d = fit_diamond(&alpha, &rho);
        assert_eq!(d.ax_min_mps2, 0.0);
        assert!(fit_angles().iter().all(|&a| d.radius(a) == 0.0));
    }
}
