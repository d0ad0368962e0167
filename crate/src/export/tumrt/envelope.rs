//! The g-g envelope of one slice as a closed polygon, and its radius ρ(α) by ray casting
//! (the construction is described in the [`tumrt`](super) module docs).

use std::f64::consts::{FRAC_PI_2, PI};

use crate::error::{Error, Result};
use crate::num::max0;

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
    /// Builds the envelope from feasible points (a_x, a_y) [m/s²] (any order, a_y ≥ 0);
    /// refuses points whose envelope does not enclose the origin, saying what is missing.
    pub fn new(points: &[(f64, f64)]) -> Result<Self> {
        Self::build(points).map_err(|why| {
            Error::invalid(
                "envelope",
                format!("{} feasible points", points.len()),
                format!(
                    "{why}; it needs feasible points at some a_x < 0 and some a_x >= 0 with \
                     a_y > 0 at a_x = 0"
                ),
            )
        })
    }

    /// [`Envelope::new`], returning only what is missing, for the caller's error message.
    pub(super) fn build(points: &[(f64, f64)]) -> std::result::Result<Self, &'static str> {
        let mut pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| (x, max0(y)))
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

#[cfg(test)]
pub(super) mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::super::{alpha_list, fit_diamond};
    use super::*;
    use crate::num::linspace;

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

    pub(in crate::export::tumrt) fn fine_circle_rho() -> (Vec<f64>, Vec<f64>) {
        let ax = linspace(FINE_AX.0, FINE_AX.1, FINE_AX.2);
        let env = Envelope::new(&circle_points(&ax)).unwrap();
        let alpha = alpha_list();
        let rho = alpha.iter().map(|&a| env.rho(a)).collect();
        (alpha, rho)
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
        assert_eq!(Envelope::build(&[]), Err("it has no feasible run"));
        for (points, why) in [
            (&[][..], "it has no feasible run"),
            (&[(0.0, 5.0), (3.0, 4.0)][..], "braking"),
            (&[(-3.0, 5.0), (-1.0, 4.0)][..], "hold this speed"),
            (&[(-3.0, 5.0), (0.0, 0.0), (2.0, 3.0)][..], "origin"),
        ] {
            assert!(Envelope::build(points).unwrap_err().contains(why));
            let e = Envelope::new(points).unwrap_err();
            assert!(matches!(e, Error::InvalidParameter { .. }), "{e:?}");
            let text = e.to_string();
            assert!(text.contains("envelope") && text.contains(why), "{text}");
        }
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
}
