//! The four stateless tire models (spec §5) behind one static interface.
//!
//! A [`TireModel`] value is the tire of one wheel with its parameters and its fixed camber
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

use super::params::schema::Visitor;

/// A tire model of one wheel: parameters and camber resolved at construction.
pub trait TireModel: Clone + std::fmt::Debug {
    /// The parameter set of one wheel.
    type Params: Clone + std::fmt::Debug + PartialEq;

    /// Resolves `params` for a wheel with camber γ = `camber_rad` (tire-model convention,
    /// γ > 0 clockwise seen from behind; the vehicle passes −camber_out, §4.5).
    fn new(params: &Self::Params, camber_rad: f64) -> Self;

    /// (F_x, F_y) [N] in the tire frame for slip κ, slip angle α [rad] (OCD sign: α > 0 when
    /// the contact patch moves right) and load F_z [N].
    fn forces(&self, kappa: f64, alpha_rad: f64, fz_n: f64) -> [f64; 2];
}

/// One stand-alone evaluation (spec §10.1): `T::new(params, γ).forces(κ, α, F_z)`.
pub fn evaluate<T: TireModel>(
    params: &T::Params,
    kappa: f64,
    alpha_rad: f64,
    fz_n: f64,
    camber_rad: f64,
) -> [f64; 2] {
    T::new(params, camber_rad).forces(kappa, alpha_rad, fz_n)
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
