//! MF52 tire (spec §5.4): Magic Formula 5.2/6.1-style forces with combined slip, the four
//! tires of the car at once.
//!
//! Everything that depends only on the parameters and the (fixed) camber of each wheel is
//! computed once in [`Mf52Tire::new`], one lane per wheel. Per call there remain: one `exp`,
//! three calls each for the pure F_x0 and F_y0, and the combined-slip weights, which take
//! `atan` + `cos` per g(·) unless C = 1 or 2 and E = 0 (then they are algebraic, see
//! [`super::magic`]; the two g of a weight ratio are one fraction). K_y is algebraic for
//! PKY4 = 2, and S_Vyκ is skipped when RVY6 = 0 (it is then 0); 1/F'_z0 is a product.
//! Each transcendental is one call over the four lanes: atan and exp `libm`'s bits
//! ([`crate::model::ocd::lanes::fdlibm`]), sin and cos of C·atan within 2 ulp of them for
//! |C| ≤ 2 ([`crate::model::ocd::lanes::bounded`]).

use super::magic::{argument, cos_atan, ShapeFactor};
pub use super::mf52_params::Mf52Params;
use super::TireModel;
use crate::model::ocd::lanes::fdlibm::{atan, exp, sin};
use crate::model::ocd::lanes::{F4, M4};

/// The four MF52 tires (FL, FR, RL, RR), parameters and camber resolved, one lane each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mf52Tire {
    /// F'_z0 = LFZO·FNOMIN [N].
    fz0_n: F4,
    /// 1/F'_z0 [1/N].
    inv_fz0: F4,
    /// sin γ.
    gs: F4,

    // Pure longitudinal slip.
    phx1: F4,
    phx2: F4,
    lhx: F4,
    pvx1: F4,
    pvx2: F4,
    /// LVX·LMUX.
    lvx_lmux: F4,
    /// C_x = PCX1·LCX.
    c_x: F4,
    c_x_shape: ShapeFactor,
    pdx1: F4,
    pdx2: F4,
    lmux: F4,
    pex1: F4,
    pex2: F4,
    pex3: F4,
    pex4: F4,
    lex: F4,
    pkx1: F4,
    pkx2: F4,
    pkx3: F4,
    lkx: F4,

    // Pure lateral slip.
    pky6: F4,
    pky7: F4,
    lkyg: F4,
    pvy3: F4,
    pvy4: F4,
    /// γ*·LKYG·LMUY.
    svyg_scale: F4,
    pvy1: F4,
    pvy2: F4,
    /// LVY·LMUY.
    lvy_lmuy: F4,
    /// PKY1·F'_z0·(1 − PKY3|γ*|).
    ky_peak_n: F4,
    /// 1/((PKY2 + PKY5 γ*²)·F'_z0) [1/N].
    inv_ky_load: F4,
    pky4_shape: ShapeFactor,
    lky: F4,
    phy1: F4,
    phy2: F4,
    lhy: F4,
    /// C_y = PCY1·LCY.
    c_y: F4,
    c_y_shape: ShapeFactor,
    pdy1: F4,
    pdy2: F4,
    /// (1 − PDY3 γ*²)·LMUY.
    dy_scale: F4,
    pey1: F4,
    pey2: F4,
    /// 1 + PEY5 γ*².
    ey_base: F4,
    /// PEY3 + PEY4 γ*.
    ey_asym: F4,
    ley: F4,

    // Combined slip, longitudinal.
    /// (RBX1 + RBX3 γ*²)·LXAL.
    bxa_base: F4,
    rbx2: F4,
    cxa_shape: ShapeFactor,
    rex1: F4,
    rex2: F4,
    rhx1: F4,

    // Combined slip, lateral.
    /// LMUY / (1 + PDY3 γ*²).
    muyc_scale: F4,
    rvy1: F4,
    rvy2: F4,
    /// RVY3·γ*.
    rvy3_g: F4,
    rvy4: F4,
    rvy5: F4,
    rvy6: F4,
    /// RVY6 = 0: S_Vyκ = 0 on that tire.
    no_svyk: M4,
    lvyka: F4,
    /// (RBY1 + RBY4 γ*²)·LYKA.
    byk_base: F4,
    rby2: F4,
    rby3: F4,
    cyk_shape: ShapeFactor,
    rey1: F4,
    rey2: F4,
    rhy1: F4,
    rhy2: F4,
}

/// g(B, C, E; u₁)/g(B, C, E; u₂), g(B, C, E; u) = cos(C atan(B u − E(B u − atan B u)))
/// (spec §5.4).
#[inline(always)]
fn weight_ratio(b: F4, c: ShapeFactor, e: F4, u1: F4, u2: F4) -> F4 {
    c.cos_c_atan_ratio(argument(b, e, u1), argument(b, e, u2))
}

impl TireModel for Mf52Tire {
    type Params = Mf52Params;

    fn new(params: &[Mf52Params; 4], camber_rad: [f64; 4]) -> Self {
        // A coefficient of the four wheels, one lane each.
        macro_rules! w {
            ($field:ident) => {
                F4::new(params.each_ref().map(|p| p.$field))
            };
        }
        let fz0 = w!(lfzo) * w!(fnomin_n);
        let gs = F4::new(camber_rad.map(libm::sin));
        let g2 = gs * gs;
        Self {
            fz0_n: fz0,
            inv_fz0: 1.0 / fz0,
            gs,
            phx1: w!(phx1),
            phx2: w!(phx2),
            lhx: w!(lhx),
            pvx1: w!(pvx1),
            pvx2: w!(pvx2),
            lvx_lmux: w!(lvx) * w!(lmux),
            c_x: w!(pcx1) * w!(lcx),
            c_x_shape: ShapeFactor::new(w!(pcx1) * w!(lcx)),
            pdx1: w!(pdx1),
            pdx2: w!(pdx2),
            lmux: w!(lmux),
            pex1: w!(pex1),
            pex2: w!(pex2),
            pex3: w!(pex3),
            pex4: w!(pex4),
            lex: w!(lex),
            pkx1: w!(pkx1),
            pkx2: w!(pkx2),
            pkx3: w!(pkx3),
            lkx: w!(lkx),
            pky6: w!(pky6),
            pky7: w!(pky7),
            lkyg: w!(lkyg),
            pvy3: w!(pvy3),
            pvy4: w!(pvy4),
            svyg_scale: gs * w!(lkyg) * w!(lmuy),
            pvy1: w!(pvy1),
            pvy2: w!(pvy2),
            lvy_lmuy: w!(lvy) * w!(lmuy),
            ky_peak_n: w!(pky1) * fz0 * (1.0 - w!(pky3) * gs.abs()),
            inv_ky_load: 1.0 / ((w!(pky2) + w!(pky5) * g2) * fz0),
            pky4_shape: ShapeFactor::new(w!(pky4)),
            lky: w!(lky),
            phy1: w!(phy1),
            phy2: w!(phy2),
            lhy: w!(lhy),
            c_y: w!(pcy1) * w!(lcy),
            c_y_shape: ShapeFactor::new(w!(pcy1) * w!(lcy)),
            pdy1: w!(pdy1),
            pdy2: w!(pdy2),
            dy_scale: (1.0 - w!(pdy3) * g2) * w!(lmuy),
            pey1: w!(pey1),
            pey2: w!(pey2),
            ey_base: 1.0 + w!(pey5) * g2,
            ey_asym: w!(pey3) + w!(pey4) * gs,
            ley: w!(ley),
            bxa_base: (w!(rbx1) + w!(rbx3) * g2) * w!(lxal),
            rbx2: w!(rbx2),
            cxa_shape: ShapeFactor::new(w!(rcx1)),
            rex1: w!(rex1),
            rex2: w!(rex2),
            rhx1: w!(rhx1),
            muyc_scale: w!(lmuy) / (1.0 + w!(pdy3) * g2),
            rvy1: w!(rvy1),
            rvy2: w!(rvy2),
            rvy3_g: w!(rvy3) * gs,
            rvy4: w!(rvy4),
            rvy5: w!(rvy5),
            rvy6: w!(rvy6),
            no_svyk: M4::new(params.each_ref().map(|p| p.rvy6 == 0.0)),
            lvyka: w!(lvyka),
            byk_base: (w!(rby1) + w!(rby4) * g2) * w!(lyka),
            rby2: w!(rby2),
            rby3: w!(rby3),
            cyk_shape: ShapeFactor::new(w!(rcy1)),
            rey1: w!(rey1),
            rey2: w!(rey2),
            rhy1: w!(rhy1),
            rhy2: w!(rhy2),
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: F4, alpha_rad: F4, fz: F4) -> [F4; 2] {
        // OCD → MF slip-angle sign.
        let alpha = -alpha_rad;
        let dfz = (fz - self.fz0_n) * self.inv_fz0;

        // Pure longitudinal slip.
        let s_hx = (self.phx1 + self.phx2 * dfz) * self.lhx;
        let s_vx = fz * (self.pvx1 + self.pvx2 * dfz) * self.lvx_lmux;
        let kappa_x = kappa + s_hx;
        let d_x = (self.pdx1 + self.pdx2 * dfz) * self.lmux * fz;
        let e_x = (self.pex1 + self.pex2 * dfz + self.pex3 * dfz * dfz)
            * (1.0 - self.pex4 * kappa_x.sgn())
            * self.lex;
        let k_x = fz * (self.pkx1 + self.pkx2 * dfz) * exp(self.pkx3 * dfz) * self.lkx;
        let b_x = k_x / (self.c_x * d_x);
        let f_x0 = d_x * self.c_x_shape.sin_c_atan(argument(b_x, e_x, kappa_x)) + s_vx;

        // Pure lateral slip.
        let k_yg0 = fz * (self.pky6 + self.pky7 * dfz) * self.lkyg;
        let s_vyg = fz * (self.pvy3 + self.pvy4 * dfz) * self.svyg_scale;
        let s_vy = fz * (self.pvy1 + self.pvy2 * dfz) * self.lvy_lmuy + s_vyg;
        let k_y = self.ky_peak_n * self.pky4_shape.sin_c_atan(fz * self.inv_ky_load) * self.lky;
        let s_hy = (self.phy1 + self.phy2 * dfz) * self.lhy + (k_yg0 * self.gs - s_vyg) / k_y;
        let alpha_y = alpha + s_hy;
        let d_y = (self.pdy1 + self.pdy2 * dfz) * self.dy_scale * fz;
        let b_y = k_y / (self.c_y * d_y);
        let e_y = (self.pey1 + self.pey2 * dfz)
            * (self.ey_base - self.ey_asym * alpha_y.sgn())
            * self.ley;
        let f_y0 = d_y * self.c_y_shape.sin_c_atan(argument(b_y, e_y, alpha_y)) + s_vy;

        // Combined slip, longitudinal (raw κ).
        let b_xa = self.bxa_base * cos_atan(self.rbx2 * kappa);
        let e_xa = self.rex1 + self.rex2 * dfz;
        let g_x = weight_ratio(b_xa, self.cxa_shape, e_xa, alpha + self.rhx1, self.rhx1);
        let f_x = g_x * f_x0;

        // Combined slip, lateral.
        let s_vyk = if self.no_svyk.all() {
            // sin(RVY5·atan 0) = 0.
            F4::splat(0.0)
        } else {
            let mu_yc = (self.pdy1 + self.pdy2 * dfz) * self.muyc_scale;
            let d_vyk = mu_yc
                * fz
                * (self.rvy1 + self.rvy2 * dfz + self.rvy3_g)
                * cos_atan(self.rvy4 * alpha);
            let s = d_vyk * sin(self.rvy5 * atan(self.rvy6 * kappa)) * self.lvyka;
            F4::select(self.no_svyk, F4::splat(0.0), s)
        };
        let b_yk = self.byk_base * cos_atan(self.rby2 * (alpha - self.rby3));
        let e_yk = self.rey1 + self.rey2 * dfz;
        let s_hyk = self.rhy1 + self.rhy2 * dfz;
        let g_y = weight_ratio(b_yk, self.cyk_shape, e_yk, kappa + s_hyk, s_hyk);
        let f_y = g_y * f_y0 + s_vyk;

        [f_x, f_y]
    }
}
