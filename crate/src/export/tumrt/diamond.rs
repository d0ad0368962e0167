//! The diamond under-approximation of one slice's ρ(α) and its deterministic fit (a
//! closed-form cap, a coarse grid, a compass search, tightening by bisection; see
//! [`fit_diamond`]).

use std::f64::consts::FRAC_PI_2;

use crate::num::{interp, linspace, max_of, min_of};

/// Number of angles in [−π/2, π/2] at which the diamond must stay inside ρ, as the
/// published fit.
pub const N_FIT: usize = 200;

/// The angles of the diamond fit \[rad\]: `numpy.linspace(−π/2, π/2, 200)`.
pub fn fit_angles() -> Vec<f64> {
    linspace(-FRAC_PI_2, FRAC_PI_2, N_FIT)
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
        min_of(
            self.x_hi,
            (0..self.s.len())
                .filter(|&j| self.acc[j] && Self::q(pw, j, ia, iy) < pw.r[j])
                .map(|j| self.cap_at[j]),
        )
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
    let worst = max_of(
        0.0,
        angles.iter().zip(&problem.rho).map(|(&a, &r)| {
            let rd = d.radius(a);
            if rd <= r {
                0.0
            } else if r > 0.0 {
                rd / r
            } else {
                f64::INFINITY
            }
        }),
    );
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

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::super::alpha_list;
    use super::super::envelope::tests::fine_circle_rho;
    use super::*;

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
