//! The four stateless tire models (spec §5) behind one static interface.
//!
//! A [`TireModel`] value is the four tires of the car with their parameters and fixed cambers
//! resolved; [`TireModel::forces`] is the per-call evaluation in OCD conventions (§4.3, §4.5).

mod linear;
mod magic;
mod mf52;
mod mf52_params;
mod mf_simple;
mod mf_simple_extended;

pub use linear::{LinearTire, LinearTireParams};
pub use mf52::{Mf52Params, Mf52Tire};
pub use mf_simple::{MfSimpleParams, MfSimpleTire};
pub use mf_simple_extended::{
    MfSimpleExtendedParams, MfSimpleExtendedTire, MfSimpleExtensionParams,
};

use super::lanes::F4;
use super::params::schema::Visitor;

/// A tire model: the four tires of the car (FL, FR, RL, RR), each with its parameters and
/// its fixed camber resolved at construction, evaluated together (one [`F4`] lane per
/// tire, so the formula is written once and the four evaluations vectorise).
pub trait TireModel: Clone + std::fmt::Debug + Send + Sync + 'static {
    /// The parameter set of one wheel.
    type Params: Clone + std::fmt::Debug + PartialEq;

    /// Resolves `params[i]` for wheel i with camber γ_i = `camber_rad[i]` (tire-model
    /// convention, γ > 0 clockwise seen from behind; the vehicle passes −camber_out, §4.5).
    fn new(params: &[Self::Params; 4], camber_rad: [f64; 4]) -> Self;

    /// (F_x, F_y) [N] in each tire's frame for slips κ, slip angles α [rad] (OCD sign: α > 0
    /// when the contact patch moves right) and loads F_z [N], lane i for tire i.
    fn forces(&self, kappa: F4, alpha_rad: F4, fz_n: F4) -> [F4; 2];
}

/// One stand-alone evaluation (spec §10.1): the tire `params` at camber γ, as each of the
/// four tires of [`TireModel::new`] (so it is the formula the model runs), lane 0 read.
pub fn evaluate<T: TireModel>(
    params: &T::Params,
    kappa: f64,
    alpha_rad: f64,
    fz_n: f64,
    camber_rad: f64,
) -> [f64; 2] {
    let tires = T::new(&std::array::from_fn(|_| params.clone()), [camber_rad; 4]);
    let [fx, fy] = tires.forces(F4::splat(kappa), F4::splat(alpha_rad), F4::splat(fz_n));
    [fx.lane(0), fy.lane(0)]
}

/// The tire model of a parameter file (spec §5, §7.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TireKind {
    /// LINEAR (§5.1).
    Linear,
    /// MF_SIMPLE (§5.2).
    MfSimple,
    /// MF_SIMPLE_EXTENDED (§5.3).
    MfSimpleExtended,
    /// MF52 (§5.4).
    Mf52,
}

impl TireKind {
    /// Every kind, in a fixed order.
    pub const ALL: [TireKind; 4] = [
        TireKind::Linear,
        TireKind::MfSimple,
        TireKind::MfSimpleExtended,
        TireKind::Mf52,
    ];

    /// The upstream name (as in the file names).
    pub fn name(self) -> &'static str {
        match self {
            TireKind::Linear => "LINEAR",
            TireKind::MfSimple => "MF_SIMPLE",
            TireKind::MfSimpleExtended => "MF_SIMPLE_EXTENDED",
            TireKind::Mf52 => "MF52",
        }
    }
}

/// Upstream wheel names in tire keys, FL, FR, RL, RR.
pub const TIRE_WHEEL_NAMES: [&str; 4] = ["front_left", "front_right", "rear_left", "rear_right"];

/// Key prefix of the tire parameters of one wheel (spec §7.4).
pub fn tire_prefix(wheel: usize) -> String {
    format!(
        "vehicle_dynamics_double_track.z.tire_model.{}.",
        TIRE_WHEEL_NAMES[wheel]
    )
}

/// The tire parameters of all four wheels (FL, FR, RL, RR), one model for all.
#[derive(Clone, Debug, PartialEq)]
pub enum TireParams {
    /// LINEAR.
    Linear([LinearTireParams; 4]),
    /// MF_SIMPLE.
    MfSimple([MfSimpleParams; 4]),
    /// MF_SIMPLE_EXTENDED.
    MfSimpleExtended([MfSimpleExtendedParams; 4]),
    /// MF52 (boxed: 400 coefficients).
    Mf52(Box<[Mf52Params; 4]>),
}

impl TireParams {
    /// Empty parameters of `kind`, to be filled by a visitor.
    pub fn blank(kind: TireKind) -> Self {
        match kind {
            TireKind::Linear => TireParams::Linear(Default::default()),
            TireKind::MfSimple => TireParams::MfSimple(Default::default()),
            TireKind::MfSimpleExtended => TireParams::MfSimpleExtended(Default::default()),
            TireKind::Mf52 => TireParams::Mf52(Box::default()),
        }
    }

    /// Which model these parameters belong to.
    pub fn kind(&self) -> TireKind {
        match self {
            TireParams::Linear(_) => TireKind::Linear,
            TireParams::MfSimple(_) => TireKind::MfSimple,
            TireParams::MfSimpleExtended(_) => TireKind::MfSimpleExtended,
            TireParams::Mf52(_) => TireKind::Mf52,
        }
    }

    /// Hands every field of every wheel, with its full key, to `v`.
    pub fn visit(&mut self, v: &mut dyn Visitor) {
        for wheel in 0..4 {
            let prefix = tire_prefix(wheel);
            match self {
                TireParams::Linear(p) => p[wheel].visit(&prefix, v),
                TireParams::MfSimple(p) => p[wheel].visit(&prefix, v),
                TireParams::MfSimpleExtended(p) => p[wheel].visit(&prefix, v),
                TireParams::Mf52(p) => p[wheel].visit(&prefix, v),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ocd::OcdParams;

    /// Spec §10.1: (κ, α, F_z, γ) and (F_x, F_y) for MF52, MF_SIMPLE, MF_SIMPLE_EXTENDED,
    /// LINEAR.
    #[allow(clippy::type_complexity)]
    const CASES: [([f64; 4], [[f64; 2]; 4]); 7] = [
        (
            [0.0, 0.0, 3000.0, 0.0],
            [[0.0, -162.352848214], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]],
        ),
        (
            [0.05, 0.0, 3000.0, 0.0],
            [
                [3315.80730796, -149.375364878],
                [5033.1704187, 0.0],
                [5033.1704187, 0.0],
                [450000.0, 0.0],
            ],
        ),
        (
            [0.0, 0.05, 3000.0, 0.0],
            [
                [0.0, 3111.85994015],
                [0.0, 3758.21793826],
                [0.0, 3758.21793826],
                [0.0, -15.0],
            ],
        ),
        (
            [0.05, 0.05, 3000.0, 0.0],
            [
                [2570.50893482, 2992.42862702],
                [5033.1704187, 3758.21793826],
                [3590.44707209, 3302.03973484],
                [450000.0, -15.0],
            ],
        ),
        (
            [-0.1, -0.1, 4500.0, 0.0],
            [
                [-3927.24677094, -3528.63770463],
                [-7277.8311475, -7643.17088301],
                [-4565.54932149, -5048.21645475],
                [-1350000.0, 45.0],
            ],
        ),
        (
            [0.02, 0.03, 2000.0, -0.02],
            [
                [967.443307412, 1630.60381428],
                [2285.98229888, 1600.7327204],
                [1761.10844641, 1610.89055009],
                [120000.0, -6.0],
            ],
        ),
        (
            [0.2, 0.2, 3000.0, 0.0],
            [
                [2408.74239071, 2712.8927515],
                [3926.1254131, 4407.81924368],
                [2342.09067966, 2835.37288416],
                [1800000.0, -60.0],
            ],
        ),
    ];

    /// Relative error, or the absolute error where the reference is 0 (≤ 1e-12 expected).
    fn error(got: f64, want: f64) -> f64 {
        if want == 0.0 {
            got.abs()
        } else {
            ((got - want) / want).abs()
        }
    }

    fn front_left(name: &str) -> TireParams {
        OcdParams::builtin(name).unwrap().tires
    }

    fn check(model: usize, eval: impl Fn([f64; 4]) -> [f64; 2]) {
        let mut worst: f64 = 0.0;
        for (input, outputs) in CASES {
            let got = eval(input);
            for k in 0..2 {
                let want = outputs[model][k];
                let e = error(got[k], want);
                let limit = if want == 0.0 { 1e-12 } else { 1e-9 };
                assert!(
                    e <= limit,
                    "model {model}, input {input:?}, component {k}: got {}, want {want}",
                    got[k]
                );
                if want != 0.0 {
                    worst = worst.max(e);
                }
            }
        }
        eprintln!("tire model {model}: worst relative error {worst:.2e}");
    }

    #[test]
    fn mf52_reference_values() {
        let TireParams::Mf52(p) = front_left("ocd-mf52") else {
            panic!("not MF52")
        };
        check(0, |[k, a, fz, g]| evaluate::<Mf52Tire>(&p[0], k, a, fz, g));
    }

    #[test]
    fn mf_simple_reference_values() {
        let TireParams::MfSimple(p) = front_left("ocd-mf-simple") else {
            panic!("not MF_SIMPLE")
        };
        check(1, |[k, a, fz, g]| {
            evaluate::<MfSimpleTire>(&p[0], k, a, fz, g)
        });
    }

    #[test]
    fn mf_simple_extended_reference_values() {
        let TireParams::MfSimpleExtended(p) = front_left("ocd-mf-simple-extended") else {
            panic!("not MF_SIMPLE_EXTENDED")
        };
        check(2, |[k, a, fz, g]| {
            evaluate::<MfSimpleExtendedTire>(&p[0], k, a, fz, g)
        });
    }

    #[test]
    fn linear_reference_values() {
        let TireParams::Linear(p) = front_left("ocd-linear") else {
            panic!("not LINEAR")
        };
        check(3, |[k, a, fz, g]| {
            evaluate::<LinearTire>(&p[0], k, a, fz, g)
        });
        // The "−0" of the table: C_α·0·F_z with C_α < 0.
        let fy = evaluate::<LinearTire>(&p[0], 0.0, 0.0, 3000.0, 0.0)[1];
        assert!(fy == 0.0 && fy.is_sign_negative());
    }
}
