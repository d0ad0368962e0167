//! The two stateless aerodynamics models (spec §6) behind one static interface.

mod default;
mod ride_height;

pub use default::{DefaultAero, DefaultAeroParams};
pub use ride_height::{RideHeightAero, RideHeightAeroParams};

use super::math::min;
use super::params::schema::{ocd_params, Visitor};

/// Key prefix of the aerodynamics parameters (spec §7.3).
pub const AERO_PREFIX: &str = "vehicle_dynamics_double_track.aerodynamics.";

ocd_params! {
    /// Parameters both aero models share (spec §7.3).
    pub struct AeroCommonParams {
        /// Air density ρ [kg/m³].
        air_density_kgpm3: f64 = "air_density_kgpm3", NonNegative;
        /// Reference area A [m²].
        a_m2: f64 = "A_m2", NonNegative;
        /// Drag coefficient c_d, for x and y flow [–].
        c_d: f64 = "c_d", Finite;
    }
}

/// Forces [N] and moments [N m] at the CoG, body frame (z up).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AeroLoads {
    /// F^a_x [N].
    pub fx_n: f64,
    /// F^a_y [N].
    pub fy_n: f64,
    /// F^a_z [N] (negative: downforce).
    pub fz_n: f64,
    /// M^a_y [N m] (positive: nose down).
    pub my_nm: f64,
}

/// An aerodynamics model: parameters resolved at construction. M^a_x = M^a_z = 0 for both
/// models (spec §6).
pub trait AeroModel: Clone + std::fmt::Debug + Send + Sync + 'static {
    /// The loads at body velocity (v_x, v_y), wind (w_x, w_y) in the body frame, pitch θ and
    /// heave z (spec §4.8).
    fn loads(&self, v_x: f64, v_y: f64, wind_mps: [f64; 2], theta_rad: f64, z_m: f64) -> AeroLoads;
}

/// Drag −½ c_d ρ A v̄² sg(v̄) of both models, sg(u) = −1 for u < 0, else +1 (spec §6.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Drag {
    /// ½ c_d ρ A [kg/m].
    half_cd_rho_a: f64,
    /// ½ ρ A [kg/m].
    pub half_rho_a: f64,
}

impl Drag {
    pub(crate) fn new(p: &AeroCommonParams) -> Self {
        Self {
            half_cd_rho_a: 0.5 * p.c_d * p.air_density_kgpm3 * p.a_m2,
            half_rho_a: 0.5 * p.air_density_kgpm3 * p.a_m2,
        }
    }

    /// (F^a_x, F^a_y) for the relative air speeds.
    #[inline(always)]
    pub(crate) fn forces(&self, vx_rel: f64, vy_rel: f64) -> (f64, f64) {
        let sg = |u: f64| if u < 0.0 { -1.0 } else { 1.0 };
        (
            -self.half_cd_rho_a * (vx_rel * vx_rel) * sg(vx_rel),
            -self.half_cd_rho_a * (vy_rel * vy_rel) * sg(vy_rel),
        )
    }
}

/// The aerodynamics model of a parameter file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AeroKind {
    /// DEFAULT (§6.2): constant c_l plus tables.
    Default,
    /// RIDE_HEIGHT (§6.3): lift surfaces in front and rear ride height.
    RideHeight,
}

impl AeroKind {
    /// Both kinds.
    pub const ALL: [AeroKind; 2] = [AeroKind::Default, AeroKind::RideHeight];

    /// The upstream name (as in the file names).
    pub fn name(self) -> &'static str {
        match self {
            AeroKind::Default => "DEFAULT",
            AeroKind::RideHeight => "RIDE_HEIGHT",
        }
    }
}

/// The aerodynamics parameters of either model.
#[derive(Clone, Debug, PartialEq)]
pub struct AeroParams {
    /// ρ, A and c_d.
    pub common: AeroCommonParams,
    /// The model-specific part.
    pub model: AeroModelParams,
}

/// The model-specific aerodynamics parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum AeroModelParams {
    /// DEFAULT.
    Default(DefaultAeroParams),
    /// RIDE_HEIGHT.
    RideHeight(RideHeightAeroParams),
}

impl AeroParams {
    /// Empty parameters of `kind`, to be filled by a visitor.
    pub fn blank(kind: AeroKind) -> Self {
        Self {
            common: AeroCommonParams::default(),
            model: match kind {
                AeroKind::Default => AeroModelParams::Default(DefaultAeroParams::default()),
                AeroKind::RideHeight => {
                    AeroModelParams::RideHeight(RideHeightAeroParams::default())
                }
            },
        }
    }

    /// Which model these parameters belong to.
    pub fn kind(&self) -> AeroKind {
        match self.model {
            AeroModelParams::Default(_) => AeroKind::Default,
            AeroModelParams::RideHeight(_) => AeroKind::RideHeight,
        }
    }

    /// Hands every field, with its full key, to `v`.
    pub fn visit(&mut self, v: &mut dyn Visitor) {
        self.common.visit(AERO_PREFIX, v);
        match &mut self.model {
            AeroModelParams::Default(p) => p.visit(AERO_PREFIX, v),
            AeroModelParams::RideHeight(p) => p.visit(AERO_PREFIX, v),
        }
    }
}

/// clamp(c, 0, 5) of the ride-height lift surfaces (spec §6.3).
#[inline(always)]
pub(crate) fn clamp_lift(c: f64) -> f64 {
    min(super::math::max(c, 0.0), 5.0)
}
