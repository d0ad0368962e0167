//! MF52 tire (spec §5.4): Magic Formula 5.2/6.1-style forces with combined slip.
//!
//! Everything that depends only on the parameters and the (fixed) camber of the wheel is
//! computed once in [`Mf52Tire::new`]. Per call there remain: one `exp`, three calls each
//! for the pure F_x0 and F_y0, and the combined-slip weights, which take `atan` + `cos` per
//! g(·) unless C = 1 or 2 and E = 0 (then they are algebraic, see [`super::magic`]). K_y
//! is algebraic for PKY4 = 2, and S_Vyκ is skipped when RVY6 = 0 (it is then 0).

use super::magic::{argument, cos_atan, ShapeFactor};
pub use super::mf52_params::Mf52Params;
use super::TireModel;
use crate::model::ocd::math::sgn;

/// The MF52 tire of one wheel, camber resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mf52Tire {
    /// F'_z0 = LFZO·FNOMIN [N].
    fz0_n: f64,
    /// sin γ.
    gs: f64,

    // Pure longitudinal slip.
    phx1: f64,
    phx2: f64,
    lhx: f64,
    pvx1: f64,
    pvx2: f64,
    /// LVX·LMUX.
    lvx_lmux: f64,
    /// C_x = PCX1·LCX.
    c_x: f64,
    c_x_shape: ShapeFactor,
    pdx1: f64,
    pdx2: f64,
    lmux: f64,
    pex1: f64,
    pex2: f64,
    pex3: f64,
    pex4: f64,
    lex: f64,
    pkx1: f64,
    pkx2: f64,
    pkx3: f64,
    lkx: f64,

    // Pure lateral slip.
    pky6: f64,
    pky7: f64,
    lkyg: f64,
    pvy3: f64,
    pvy4: f64,
    /// γ*·LKYG·LMUY.
    svyg_scale: f64,
    pvy1: f64,
    pvy2: f64,
    /// LVY·LMUY.
    lvy_lmuy: f64,
    /// PKY1·F'_z0·(1 − PKY3|γ*|).
    ky_peak_n: f64,
    /// (PKY2 + PKY5 γ*²)·F'_z0 [N].
    ky_load_n: f64,
    pky4_shape: ShapeFactor,
    lky: f64,
    phy1: f64,
    phy2: f64,
    lhy: f64,
    /// C_y = PCY1·LCY.
    c_y: f64,
    c_y_shape: ShapeFactor,
    pdy1: f64,
    pdy2: f64,
    /// (1 − PDY3 γ*²)·LMUY.
    dy_scale: f64,
    pey1: f64,
    pey2: f64,
    /// 1 + PEY5 γ*².
    ey_base: f64,
    /// PEY3 + PEY4 γ*.
    ey_asym: f64,
    ley: f64,

    // Combined slip, longitudinal.
    /// (RBX1 + RBX3 γ*²)·LXAL.
    bxa_base: f64,
    rbx2: f64,
    cxa_shape: ShapeFactor,
    rex1: f64,
    rex2: f64,
    rhx1: f64,

    // Combined slip, lateral.
    /// LMUY / (1 + PDY3 γ*²).
    muyc_scale: f64,
    rvy1: f64,
    rvy2: f64,
    /// RVY3·γ*.
    rvy3_g: f64,
    rvy4: f64,
    rvy5: f64,
    rvy6: f64,
    lvyka: f64,
    /// (RBY1 + RBY4 γ*²)·LYKA.
    byk_base: f64,
    rby2: f64,
    rby3: f64,
    cyk_shape: ShapeFactor,
    rey1: f64,
    rey2: f64,
    rhy1: f64,
    rhy2: f64,
}

/// g(B, C, E; u) = cos(C atan(B u − E(B u − atan B u))) (spec §5.4).
#[inline(always)]
fn weight(b: f64, c: ShapeFactor, e: f64, u: f64) -> f64 {
    c.cos_c_atan(argument(b, e, u))
}

impl TireModel for Mf52Tire {
    type Params = Mf52Params;

    fn new(p: &Mf52Params, camber_rad: f64) -> Self {
        let fz0 = p.lfzo * p.fnomin_n;
        let gs = libm::sin(camber_rad);
        let g2 = gs * gs;
        Self {
            fz0_n: fz0,
            gs,
            phx1: p.phx1,
            phx2: p.phx2,
            lhx: p.lhx,
            pvx1: p.pvx1,
            pvx2: p.pvx2,
            lvx_lmux: p.lvx * p.lmux,
            c_x: p.pcx1 * p.lcx,
            c_x_shape: ShapeFactor::new(p.pcx1 * p.lcx),
            pdx1: p.pdx1,
            pdx2: p.pdx2,
            lmux: p.lmux,
            pex1: p.pex1,
            pex2: p.pex2,
            pex3: p.pex3,
            pex4: p.pex4,
            lex: p.lex,
            pkx1: p.pkx1,
            pkx2: p.pkx2,
            pkx3: p.pkx3,
            lkx: p.lkx,
            pky6: p.pky6,
            pky7: p.pky7,
            lkyg: p.lkyg,
            pvy3: p.pvy3,
            pvy4: p.pvy4,
            svyg_scale: gs * p.lkyg * p.lmuy,
            pvy1: p.pvy1,
            pvy2: p.pvy2,
            lvy_lmuy: p.lvy * p.lmuy,
            ky_peak_n: p.pky1 * fz0 * (1.0 - p.pky3 * gs.abs()),
            ky_load_n: (p.pky2 + p.pky5 * g2) * fz0,
            pky4_shape: ShapeFactor::new(p.pky4),
            lky: p.lky,
            phy1: p.phy1,
            phy2: p.phy2,
            lhy: p.lhy,
            c_y: p.pcy1 * p.lcy,
            c_y_shape: ShapeFactor::new(p.pcy1 * p.lcy),
            pdy1: p.pdy1,
            pdy2: p.pdy2,
            dy_scale: (1.0 - p.pdy3 * g2) * p.lmuy,
            pey1: p.pey1,
            pey2: p.pey2,
            ey_base: 1.0 + p.pey5 * g2,
            ey_asym: p.pey3 + p.pey4 * gs,
            ley: p.ley,
            bxa_base: (p.rbx1 + p.rbx3 * g2) * p.lxal,
            rbx2: p.rbx2,
            cxa_shape: ShapeFactor::new(p.rcx1),
            rex1: p.rex1,
            rex2: p.rex2,
            rhx1: p.rhx1,
            muyc_scale: p.lmuy / (1.0 + p.pdy3 * g2),
            rvy1: p.rvy1,
            rvy2: p.rvy2,
            rvy3_g: p.rvy3 * gs,
            rvy4: p.rvy4,
            rvy5: p.rvy5,
            rvy6: p.rvy6,
            lvyka: p.lvyka,
            byk_base: (p.rby1 + p.rby4 * g2) * p.lyka,
            rby2: p.rby2,
            rby3: p.rby3,
            cyk_shape: ShapeFactor::new(p.rcy1),
            rey1: p.rey1,
            rey2: p.rey2,
            rhy1: p.rhy1,
            rhy2: p.rhy2,
        }
    }

    #[inline(always)]
    fn forces(&self, kappa: f64, alpha_rad: f64, fz: f64) -> [f64; 2] {
        // OCD → MF slip-angle sign.
        let alpha = -alpha_rad;
        let dfz = (fz - self.fz0_n) / self.fz0_n;

        // Pure longitudinal slip.
        let s_hx = (self.phx1 + self.phx2 * dfz) * self.lhx;
        let s_vx = fz * (self.pvx1 + self.pvx2 * dfz) * self.lvx_lmux;
        let kappa_x = kappa + s_hx;
        let d_x = (self.pdx1 + self.pdx2 * dfz) * self.lmux * fz;
        let e_x = (self.pex1 + self.pex2 * dfz + self.pex3 * dfz * dfz)
            * (1.0 - self.pex4 * sgn(kappa_x))
            * self.lex;
        let k_x = fz * (self.pkx1 + self.pkx2 * dfz) * libm::exp(self.pkx3 * dfz) * self.lkx;
        let b_x = k_x / (self.c_x * d_x);
        let f_x0 = d_x * self.c_x_shape.sin_c_atan(argument(b_x, e_x, kappa_x)) + s_vx;

        // Pure lateral slip.
        let k_yg0 = fz * (self.pky6 + self.pky7 * dfz) * self.lkyg;
        let s_vyg = fz * (self.pvy3 + self.pvy4 * dfz) * self.svyg_scale;
        let s_vy = fz * (self.pvy1 + self.pvy2 * dfz) * self.lvy_lmuy + s_vyg;
        let k_y = self.ky_peak_n * self.pky4_shape.sin_c_atan(fz / self.ky_load_n) * self.lky;
        let s_hy = (self.phy1 + self.phy2 * dfz) * self.lhy + (k_yg0 * self.gs - s_vyg) / k_y;
        let alpha_y = alpha + s_hy;
        let d_y = (self.pdy1 + self.pdy2 * dfz) * self.dy_scale * fz;
        let b_y = k_y / (self.c_y * d_y);
        let e_y =
            (self.pey1 + self.pey2 * dfz) * (self.ey_base - self.ey_asym * sgn(alpha_y)) * self.ley;
        let f_y0 = d_y * self.c_y_shape.sin_c_atan(argument(b_y, e_y, alpha_y)) + s_vy;

        // Combined slip, longitudinal (raw κ).
        let b_xa = self.bxa_base * cos_atan(self.rbx2 * kappa);
        let e_xa = self.rex1 + self.rex2 * dfz;
        let g_x = weight(b_xa, self.cxa_shape, e_xa, alpha + self.rhx1)
            / weight(b_xa, self.cxa_shape, e_xa, self.rhx1);
        let f_x = g_x * f_x0;

        // Combined slip, lateral.
        let s_vyk = if self.rvy6 == 0.0 {
            // sin(RVY5·atan 0) = 0.
            0.0
        } else {
            let mu_yc = (self.pdy1 + self.pdy2 * dfz) * self.muyc_scale;
            let d_vyk = mu_yc
                * fz
                * (self.rvy1 + self.rvy2 * dfz + self.rvy3_g)
                * cos_atan(self.rvy4 * alpha);
            d_vyk * libm::sin(self.rvy5 * libm::atan(self.rvy6 * kappa)) * self.lvyka
        };
        let b_yk = self.byk_base * cos_atan(self.rby2 * (alpha - self.rby3));
        let e_yk = self.rey1 + self.rey2 * dfz;
        let s_hyk = self.rhy1 + self.rhy2 * dfz;
        let g_y = weight(b_yk, self.cyk_shape, e_yk, kappa + s_hyk)
            / weight(b_yk, self.cyk_shape, e_yk, s_hyk);
        let f_y = g_y * f_y0 + s_vyk;

        [f_x, f_y]
    }
}
