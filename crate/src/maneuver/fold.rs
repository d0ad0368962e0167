//! The fold of the steady states, fitted to the steady holds of the stability search.
//!
//! Near the fold δ_f the steady a_y rises as a_f − c·√(δ_f − δ). Along the branch of steady
//! states δ is a smooth function of a_y cosβ with its maximum at the fold, so with four
//! holds the fold is the maximum of the cubic δ(a) through them ([`fold_fit`]); the √-law of
//! three holds ([`sqrt_fold`]), which is only the fold's asymptote, is the fallback and
//! places the search's next hold. Where the holds do not describe a fold (no fold in reach,
//! or an a_y that falls before the car leaves), [`propose`] bisects the bracket or, past an
//! interior maximum, places the next hold at the vertex of a parabola of a_y over δ.

/// A fold fitted to steady holds ([`fold_fit`]): its δ, a_y cosβ and β.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FoldFit {
    pub delta: f64,
    pub ay_vf: f64,
    pub beta: f64,
}

/// The fold of the steady holds (δ, a_y cosβ, β) below the smallest not-steady δ `hi`.
///
/// Along the branch of steady states δ is a smooth function of a, with its maximum at the
/// fold; so with four holds rising in a the fold is the maximum of the cubic δ(a) through
/// them ([`cubic_fold`]). That cubic carries the branch's curvature; the √-law of three holds
/// ([`sqrt_fold`]), which is only the fold's asymptote, overshoots by up to 0.5 % on the
/// oracle's oversteering car where the cubic is within 0.1 % below. The √-law is the
/// fallback for three holds, or where the cubic has no maximum between the last hold and `hi`.
pub(super) fn fold_fit(steady: &[(f64, f64, f64)], hi: f64) -> Option<FoldFit> {
    cubic_fold(steady, hi).or_else(|| sqrt_fold(steady, hi))
}

/// The maximum of the cubic δ(a) through the four steady holds nearest below `hi`, with β
/// from the cubic β(a) through them; `None` unless the four rise in δ and a, and the
/// maximum lies beyond the last hold, below `hi`, within one span of the holds in a.
fn cubic_fold(steady: &[(f64, f64, f64)], hi: f64) -> Option<FoldFit> {
    let below: Vec<_> = steady.iter().copied().filter(|p| p.0 < hi).collect();
    let pts = below.get(below.len().checked_sub(4)?..)?;
    if !pts.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 < w[1].1) {
        return None;
    }
    // a in units of the holds' span from the last hold: x = (a − a₄)/(a₄ − a₁).
    let (a_last, span) = (pts[3].1, pts[3].1 - pts[0].1);
    let xs: Vec<f64> = pts.iter().map(|p| (p.1 - a_last) / span).collect();
    let delta = cubic_through(&xs, &pts.iter().map(|p| p.0).collect::<Vec<_>>())?;
    let beta = cubic_through(&xs, &pts.iter().map(|p| p.2).collect::<Vec<_>>())?;
    // δ'(x) = c₁ + 2c₂x + 3c₃x² = 0 at the first maximum beyond x = 0.
    let [_, c1, c2, c3] = delta;
    let x = if c3.abs() < 1e-300 {
        (c2 < 0.0).then(|| -c1 / (2.0 * c2))?
    } else {
        let disc = c2 * c2 - 3.0 * c1 * c3;
        if disc < 0.0 {
            return None;
        }
        // The root where δ'' = 2c₂ + 6c₃x < 0: x = (−c₂ − √disc)/(3c₃) for either sign of c₃.
        (-c2 - disc.sqrt()) / (3.0 * c3)
    };
    let eval = |c: [f64; 4], x: f64| c[0] + x * (c[1] + x * (c[2] + x * c[3]));
    let curvature = 2.0 * c2 + 6.0 * c3 * x;
    let d_f = eval(delta, x);
    if !(x > 0.0 && x <= 1.0 && curvature < 0.0 && d_f < hi && d_f > pts[3].0) {
        return None;
    }
    let fit = FoldFit {
        delta: d_f,
        ay_vf: a_last + x * span,
        beta: eval(beta, x),
    };
    (fit.ay_vf.is_finite() && fit.beta.is_finite()).then_some(fit)
}

/// The coefficients [c₀, c₁, c₂, c₃] of the cubic through four points (distinct x).
fn cubic_through(x: &[f64], y: &[f64]) -> Option<[f64; 4]> {
    // Newton's divided differences, then expanded into powers of x.
    let mut d = [y[0], y[1], y[2], y[3]];
    for k in 1..4 {
        for i in (k..4).rev() {
            let h = x[i] - x[i - k];
            if h == 0.0 {
                return None;
            }
            d[i] = (d[i] - d[i - 1]) / h;
        }
    }
    // p(t) = d₀ + (t − x₀)(d₁ + (t − x₁)(d₂ + (t − x₂) d₃)), by Horner in the basis.
    let mut c = [d[3], 0.0, 0.0, 0.0];
    for k in (0..3).rev() {
        // c ← c·(t − x_k) + d_k
        let mut next = [0.0; 4];
        for j in 0..4 {
            if j + 1 < 4 {
                next[j + 1] += c[j];
            }
            next[j] -= x[k] * c[j];
        }
        next[0] += d[k];
        c = next;
    }
    c.iter().all(|v| v.is_finite()).then_some(c)
}

/// The fold through the three steady holds (δ, a_y cosβ, β) nearest below the smallest
/// not-steady δ `hi` by the √-law a = a_f − c·√(δ_f − δ): δ_f in [δ₃, hi] solves the ratio
/// of the two changes of a, then a_f and β_f follow. `None` unless the three rise in a, as
/// they do below a fold.
pub(super) fn sqrt_fold(steady: &[(f64, f64, f64)], hi: f64) -> Option<FoldFit> {
    let below: Vec<_> = steady.iter().copied().filter(|p| p.0 < hi).collect();
    let [p1, p2, p3] = below.get(below.len().checked_sub(3)?..)? else {
        return None;
    };
    if !(p1.1 < p2.1 && p2.1 < p3.1 && p1.0 < p2.0 && p2.0 < p3.0) {
        return None;
    }
    let ratio = (p3.1 - p2.1) / (p2.1 - p1.1);
    // g(δ_f) = √-law ratio − measured ratio; the law's ratio falls as δ_f rises.
    let law = |df: f64| {
        let (s1, s2, s3) = ((df - p1.0).sqrt(), (df - p2.0).sqrt(), (df - p3.0).sqrt());
        (s2 - s3) / (s1 - s2)
    };
    let (mut a, mut b) = (p3.0, hi);
    let df = if law(b) >= ratio {
        b
    } else if law(a) <= ratio {
        a
    } else {
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if law(m) > ratio {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    let (s2, s3) = ((df - p2.0).sqrt(), (df - p3.0).sqrt());
    if s2 <= s3 {
        return None;
    }
    let c = (p3.1 - p2.1) / (s2 - s3);
    let c_beta = (p3.2 - p2.2) / (s2 - s3);
    let fit = FoldFit {
        delta: df,
        ay_vf: p3.1 + c * s3,
        beta: p3.2 + c_beta * s3,
    };
    (fit.ay_vf.is_finite() && fit.beta.is_finite()).then_some(fit)
}

/// The next δ to hold within (lo, hi) given the steady holds (sorted by δ), and the fold
/// the fit puts there.
pub(super) fn propose(
    steady: &[(f64, f64)],
    lo: f64,
    hi: f64,
    ay_rel_tol: f64,
) -> (Option<f64>, Option<(f64, f64)>) {
    let bisect = Some(0.5 * (lo + hi));
    let n = steady.len();
    if n < 3 {
        // Two points cannot place a fold: the bracket's midpoint (written as lo + ½(hi − lo),
        // which rounds differently from `bisect`; kept so results keep their bits).
        return (Some(lo + 0.5 * (hi - lo)), None);
    }
    let top = &steady[n - 3..];
    let best = steady
        .iter()
        .copied()
        .fold((f64::NAN, f64::MIN), |m, p| if p.1 > m.1 { p } else { m });
    if best.0 < lo {
        // a_y fell before the car left: an interior maximum. Parabola of a_y over δ through
        // the three points around the best one.
        let i = steady.iter().position(|p| p.0 == best.0).unwrap_or(0);
        if i > 0 && i + 1 < n {
            if let Some(v) = vertex(steady[i - 1], steady[i], steady[i + 1]) {
                if v > steady[i - 1].0 && v < steady[i + 1].0 && (v - best.0).abs() > 1e-12 {
                    return (Some(v), None);
                }
            }
        }
        return (bisect, None);
    }
    // δ as a quadratic in a: δ = δ_f + p₂ (a − a_f)², p₂ < 0 at a fold.
    let swapped = [
        (top[0].1, top[0].0),
        (top[1].1, top[1].0),
        (top[2].1, top[2].0),
    ];
    if let Some((af, df, p2)) = parabola(swapped[0], swapped[1], swapped[2]) {
        let a_max = top.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        if p2 < 0.0 && af > a_max && df > lo && df <= hi {
            let target = df + p2 * (0.5 * ay_rel_tol * af).powi(2);
            let d = if target > lo && target < hi {
                target
            } else {
                0.5 * (lo + hi)
            };
            return (Some(d), Some((df, af)));
        }
    }
    (bisect, None)
}

/// The parabola y = c + p (x − x_v)² through three points: (x_v, c, p).
fn parabola(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Option<(f64, f64, f64)> {
    let (x0, y0) = a;
    let (x1, y1) = b;
    let (x2, y2) = c;
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let p = (d12 - d01) / (x2 - x0);
    if !(p.is_finite() && p != 0.0) {
        return None;
    }
    // y = y0 + d01 (x − x0) + p (x − x0)(x − x1).
    let xv = 0.5 * (x0 + x1) - d01 / (2.0 * p);
    let yv = y0 + d01 * (xv - x0) + p * (xv - x0) * (xv - x1);
    (xv.is_finite() && yv.is_finite()).then_some((xv, yv, p))
}

/// The x of the vertex of the parabola through three points.
fn vertex(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Option<f64> {
    parabola(a, b, c).map(|(x, _, _)| x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fit_finds_a_square_root_fold() {
        // a = 7.3 − 40·√(0.0168 − δ): δ = 0.0168 − (7.3 − a)²/1600.
        let a = |d: f64| 7.3 - 40.0 * (0.0168 - d).sqrt();
        let pts: Vec<(f64, f64)> = [0.0160, 0.0164, 0.0166]
            .iter()
            .map(|&d| (d, a(d)))
            .collect();
        let (next, fold) = propose(&pts, 0.0166, 0.0172, 0.005);
        let (df, af) = fold.unwrap();
        assert!(
            (df - 0.0168).abs() < 1e-12 && (af - 7.3).abs() < 1e-9,
            "{df} {af}"
        );
        // The next hold is where a = (1 − 0.0025)·a_f.
        let d = next.unwrap();
        assert!((a(d) - 0.9975 * 7.3).abs() < 1e-9, "{}", a(d));
    }

    #[test]
    fn the_fold_fit_recovers_a_square_root_law() {
        let law = |d: f64| {
            (
                7.3 - 40.0 * (0.0168 - d).sqrt(),
                -0.03 + 0.5 * (0.0168 - d).sqrt(),
            )
        };
        let pts: Vec<_> = [0.0166, 0.01675, 0.01679]
            .iter()
            .map(|&d| (d, law(d).0, law(d).1))
            .collect();
        let f = sqrt_fold(&pts, 0.01681).unwrap();
        assert!((f.delta - 0.0168).abs() < 1e-12, "{f:?}");
        assert!(
            (f.ay_vf - 7.3).abs() < 1e-9 && (f.beta + 0.03).abs() < 1e-10,
            "{f:?}"
        );
    }

    /// A branch δ(a) that is a cubic with its maximum at a = 7.3, δ = 0.0168: four holds
    /// below it give back that maximum and β there exactly; three holds fall back to the
    /// √-law.
    #[test]
    fn the_fold_fit_finds_the_maximum_of_a_cubic_branch() {
        let delta = |a: f64| 0.0168 - 2e-4 * (7.3 - a).powi(2) - 3e-5 * (7.3 - a).powi(3);
        let beta = |a: f64| -0.03 + 0.002 * (7.3 - a) + 1e-4 * (7.3 - a).powi(3);
        let pts: Vec<_> = [6.1, 6.6, 6.9, 7.1]
            .iter()
            .map(|&a| (delta(a), a, beta(a)))
            .collect();
        let f = fold_fit(&pts, 0.01681).unwrap();
        assert!(
            (f.ay_vf - 7.3).abs() < 1e-9 && (f.delta - 0.0168).abs() < 1e-13,
            "{f:?}"
        );
        assert!((f.beta + 0.03).abs() < 1e-12, "{f:?}");
        // The car left below the cubic's maximum: the cubic is not the branch.
        assert_eq!(cubic_fold(&pts, 0.01679), None);
        assert_eq!(fold_fit(&pts[1..], 0.01681), sqrt_fold(&pts[1..], 0.01681));
        let c = cubic_through(&[0.0, 1.0, 2.0, 3.0], &[1.0, 2.0, 9.0, 28.0]).unwrap();
        assert_eq!(c, [1.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn parabola_vertex() {
        let (x, y, p) = parabola((0.0, 1.0), (1.0, 0.0), (2.0, 1.0)).unwrap();
        assert_eq!((x, y, p), (1.0, 0.0, 1.0));
    }
}
