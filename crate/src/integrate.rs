//! One fixed-step Dormand–Prince 5(4) step, shared by every model.
//!
//! Only the fifth-order solution is used: no error estimate, no step control and no FSAL
//! 7th stage (double-track spec §1.5). The stage sums are formed left to right exactly as
//! the spec prescribes, `y_s = x + h·(Σ_j a_sj k_j)` and `x_{n+1} = x + (Σ_j b_j k_j)·h`,
//! so a model reproduces the upstream numbers to the last bit.

use std::ops::{Add, Mul};

/// Butcher tableau of the Dormand–Prince 5(4) pair, fifth-order weights.
pub mod tableau {
    pub const A21: f64 = 1.0 / 5.0;
    pub const A31: f64 = 3.0 / 40.0;
    pub const A32: f64 = 9.0 / 40.0;
    pub const A41: f64 = 44.0 / 45.0;
    pub const A42: f64 = -56.0 / 15.0;
    pub const A43: f64 = 32.0 / 9.0;
    pub const A51: f64 = 19372.0 / 6561.0;
    pub const A52: f64 = -25360.0 / 2187.0;
    pub const A53: f64 = 64448.0 / 6561.0;
    pub const A54: f64 = -212.0 / 729.0;
    pub const A61: f64 = 9017.0 / 3168.0;
    pub const A62: f64 = -355.0 / 33.0;
    pub const A63: f64 = 46732.0 / 5247.0;
    pub const A64: f64 = 49.0 / 176.0;
    pub const A65: f64 = -5103.0 / 18656.0;
    pub const B1: f64 = 35.0 / 384.0;
    pub const B3: f64 = 500.0 / 1113.0;
    pub const B4: f64 = 125.0 / 192.0;
    pub const B5: f64 = -2187.0 / 6784.0;
    pub const B6: f64 = 11.0 / 84.0;
}

/// A state the integrator can advance: a vector space over `f64` that is cheap to copy.
///
/// Implemented by `nalgebra::SVector<f64, N>` (and plain `f64`), so every model picks the
/// dimension it needs and nothing is allocated per step.
pub trait OdeState: Copy + Add<Output = Self> + Mul<f64, Output = Self> {}

impl<T: Copy + Add<Output = T> + Mul<f64, Output = T>> OdeState for T {}

/// Advances `x` by one step of size `h`.
///
/// `f` evaluates the right-hand side; it takes `&mut` access through the closure so a model
/// may keep per-evaluation memory (the double-track model's lagged wheel speeds) and record
/// the outputs of the last (6th) stage, which is what upstream reports.
#[inline]
pub fn dormand_prince_step<S: OdeState>(x: &mut S, h: f64, f: impl FnMut(&S) -> S) {
    stages(x, h, f);
}

/// The six stages of the step: advances `x` and returns (k₁, k₃, k₄, k₅, k₆), the slopes
/// the weights use.
#[inline(always)]
fn stages<S: OdeState>(x: &mut S, h: f64, mut f: impl FnMut(&S) -> S) -> [S; 5] {
    use tableau::*;
    let x0 = *x;
    let k1 = f(&x0);
    let k2 = f(&(x0 + (k1 * A21) * h));
    let k3 = f(&(x0 + (k1 * A31 + k2 * A32) * h));
    let k4 = f(&(x0 + (k1 * A41 + k2 * A42 + k3 * A43) * h));
    let k5 = f(&(x0 + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h));
    let k6 = f(&(x0 + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h));
    *x = x0 + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
    [k1, k3, k4, k5, k6]
}

/// Error weights e = b − b̂ of the embedded fourth-order solution (b̂₇ = 1/40 on k₇ = f(x₁)).
pub mod embedded {
    pub const E1: f64 = 71.0 / 57600.0;
    pub const E3: f64 = -71.0 / 16695.0;
    pub const E4: f64 = 71.0 / 1920.0;
    pub const E5: f64 = -17253.0 / 339200.0;
    pub const E6: f64 = 22.0 / 525.0;
    pub const E7: f64 = -1.0 / 40.0;
}

/// [`dormand_prince_step`] with the first six terms of its embedded error estimate:
/// advances `x` to the same bits and returns h·Σ_{i≤6} eᵢkᵢ; the caller adds
/// h·e₇·f(x₁) ([`embedded::E7`]) for the difference of the fifth- and fourth-order solutions
/// (so it can evaluate k₇ without touching what the step leaves behind).
#[inline]
pub fn dormand_prince_step_with_error<S: OdeState>(x: &mut S, h: f64, f: impl FnMut(&S) -> S) -> S {
    use embedded::*;
    let [k1, k3, k4, k5, k6] = stages(x, h, f);
    (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6) * h
}

#[cfg(test)]
mod tests {
    use super::tableau::*;
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector2;

    #[test]
    fn tableau_rows_sum_to_nodes_and_weights_to_one() {
        // c_s = Σ_j a_sj with c = (0, 1/5, 3/10, 4/5, 8/9, 1).
        assert_relative_eq!(A21, 0.2, epsilon = 1e-15);
        assert_relative_eq!(A31 + A32, 0.3, epsilon = 1e-15);
        assert_relative_eq!(A41 + A42 + A43, 0.8, epsilon = 1e-15);
        assert_relative_eq!(A51 + A52 + A53 + A54, 8.0 / 9.0, epsilon = 1e-14);
        assert_relative_eq!(A61 + A62 + A63 + A64 + A65, 1.0, epsilon = 1e-14);
        assert_relative_eq!(B1 + B3 + B4 + B5 + B6, 1.0, epsilon = 1e-15);
    }

    /// ẏ = −y over t ∈ [0, 1]: the global error falls by 2⁵ when h halves (fifth order).
    #[test]
    fn decay_converges_with_fifth_order() {
        let error_at = |n: u32| {
            let h = 1.0 / f64::from(n);
            let mut y = 1.0_f64;
            for _ in 0..n {
                dormand_prince_step(&mut y, h, |y| -*y);
            }
            (y - libm::exp(-1.0)).abs()
        };
        let ratio = error_at(10) / error_at(20);
        assert!(
            (ratio.log2() - 5.0).abs() < 0.3,
            "observed order {}",
            ratio.log2()
        );
    }

    /// The embedded estimate is the fifth-order step's local error to leading order: on
    /// ẏ = −y it matches the step's true error within 10 % for small h, and the step itself is
    /// the plain step's bits.
    #[test]
    fn the_error_estimate_tracks_the_local_error() {
        for h in [0.05, 0.1] {
            let (mut a, mut b) = (1.0_f64, 1.0_f64);
            dormand_prince_step(&mut a, h, |y| -*y);
            let e = dormand_prince_step_with_error(&mut b, h, |y| -*y) + -b * embedded::E7 * h;
            assert_eq!(a, b);
            // The fourth-order solution's error dominates the estimate: e ≈ y₅ − y₄.
            let y4_err = (b - e) - libm::exp(-h);
            assert!(
                y4_err.abs() > 0.0 && (e.abs() - y4_err.abs()).abs() < 0.1 * y4_err.abs(),
                "{e} {y4_err}"
            );
        }
    }

    /// A harmonic oscillator stays on its circle to the method's accuracy.
    #[test]
    fn oscillator_keeps_its_energy() {
        let mut x = Vector2::new(1.0, 0.0);
        let h = 0.01;
        for _ in 0..500 {
            dormand_prince_step(&mut x, h, |s| Vector2::new(s[1], -s[0]));
        }
        assert_relative_eq!(x.norm(), 1.0, epsilon = 1e-9);
        assert_relative_eq!(x[0], libm::cos(5.0), epsilon = 1e-9);
    }
}
