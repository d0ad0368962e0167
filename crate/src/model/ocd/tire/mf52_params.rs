//! The 100 coefficients of the MF52 tire (spec §5.4, §7.4), one set per wheel.

use crate::model::ocd::params::schema::ocd_params;

ocd_params! {
    /// Parameters of the MF52 tire (spec §7.4). Coefficients are dimensionless unless noted.
    pub struct Mf52Params {
        /// Nominal load F_z0 [N].
        fnomin_n: f64 = "FNOMIN", Positive;
        /// Scale of the nominal load.
        lfzo: f64 = "LFZO", Positive;
        /// Scale of C_x.
        lcx: f64 = "LCX", Finite;
        /// Scale of E_x.
        lex: f64 = "LEX", Finite;
        /// Scale of K_x.
        lkx: f64 = "LKX", Finite;
        /// Scale of S_Hx.
        lhx: f64 = "LHX", Finite;
        /// Scale of S_Vx.
        lvx: f64 = "LVX", Finite;
        /// Scale of the longitudinal friction (D_x, S_Vx).
        lmux: f64 = "LMUX", Finite;
        /// Scale of C_y.
        lcy: f64 = "LCY", Finite;
        /// Scale of E_y.
        ley: f64 = "LEY", Finite;
        /// Scale of K_y.
        lky: f64 = "LKY", Finite;
        /// Scale of S_Hy.
        lhy: f64 = "LHY", Finite;
        /// Scale of S_Vy.
        lvy: f64 = "LVY", Finite;
        /// Scale of the lateral friction (D_y, S_Vy, S_Vyγ, μ_y,c).
        lmuy: f64 = "LMUY", Finite;
        /// Scale of the camber stiffness (K_yγ0, S_Vyγ).
        lkyg: f64 = "LKYG", Finite;
        /// Scale of B_xα.
        lxal: f64 = "LXAL", Finite;
        /// Scale of B_yκ.
        lyka: f64 = "LYKA", Finite;
        /// Scale of S_Vyκ.
        lvyka: f64 = "LVYKA", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lgax: f64 = "LGAX", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lgay: f64 = "LGAY", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        ltr: f64 = "LTR", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lres: f64 = "LRES", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lgaz: f64 = "LGAZ", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        ls: f64 = "LS", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lsgkp: f64 = "LSGKP", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lsgal: f64 = "LSGAL", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lgyr: f64 = "LGYR", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lmx: f64 = "LMX", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lvmx: f64 = "LVMX", Finite;
        /// Moment/camber/relaxation scale (declared upstream, unused).
        lmy: f64 = "LMY", Finite;
        /// Shape factor C_x.
        pcx1: f64 = "PCX1", Finite;
        /// Longitudinal friction μ_x at F_z0.
        pdx1: f64 = "PDX1", Finite;
        /// Load dependence of μ_x.
        pdx2: f64 = "PDX2", Finite;
        /// Camber effect on μ_x (unused).
        pdx3: f64 = "PDX3", Finite;
        /// Curvature E_x at F_z0.
        pex1: f64 = "PEX1", Finite;
        /// Load dependence of E_x.
        pex2: f64 = "PEX2", Finite;
        /// Load² dependence of E_x.
        pex3: f64 = "PEX3", Finite;
        /// Drive/brake asymmetry of E_x.
        pex4: f64 = "PEX4", Finite;
        /// Slip stiffness K_x/F_z at F_z0.
        pkx1: f64 = "PKX1", Finite;
        /// Load dependence of K_x/F_z.
        pkx2: f64 = "PKX2", Finite;
        /// Exponent of the load dependence of K_x.
        pkx3: f64 = "PKX3", Finite;
        /// Horizontal shift S_Hx at F_z0.
        phx1: f64 = "PHX1", Finite;
        /// Load dependence of S_Hx.
        phx2: f64 = "PHX2", Finite;
        /// Vertical shift S_Vx/F_z at F_z0.
        pvx1: f64 = "PVX1", Finite;
        /// Load dependence of S_Vx/F_z.
        pvx2: f64 = "PVX2", Finite;
        /// Combined slip: base of B_xα.
        rbx1: f64 = "RBX1", Finite;
        /// Combined slip: κ dependence of B_xα.
        rbx2: f64 = "RBX2", Finite;
        /// Combined slip: camber² dependence of B_xα.
        rbx3: f64 = "RBX3", Finite;
        /// Combined slip: shape C_xα.
        rcx1: f64 = "RCX1", Finite;
        /// Combined slip: curvature E_xα at F_z0.
        rex1: f64 = "REX1", Finite;
        /// Combined slip: load dependence of E_xα.
        rex2: f64 = "REX2", Finite;
        /// Combined slip: shift S_Hxα.
        rhx1: f64 = "RHX1", Finite;
        /// Relaxation-length coefficient (declared upstream, unused; OCD relaxes slip itself, §4.3).
        ptx1: f64 = "PTX1", Finite;
        /// Relaxation-length coefficient (declared upstream, unused; OCD relaxes slip itself, §4.3).
        ptx2: f64 = "PTX2", Finite;
        /// Relaxation-length coefficient (declared upstream, unused; OCD relaxes slip itself, §4.3).
        ptx3: f64 = "PTX3", Finite;
        /// Shape factor C_y.
        pcy1: f64 = "PCY1", Finite;
        /// Lateral friction μ_y at F_z0.
        pdy1: f64 = "PDY1", Finite;
        /// Load dependence of μ_y.
        pdy2: f64 = "PDY2", Finite;
        /// Camber² dependence of μ_y.
        pdy3: f64 = "PDY3", Finite;
        /// Curvature E_y at F_z0.
        pey1: f64 = "PEY1", Finite;
        /// Load dependence of E_y.
        pey2: f64 = "PEY2", Finite;
        /// Asymmetry of E_y.
        pey3: f64 = "PEY3", Finite;
        /// Camber dependence of the E_y asymmetry.
        pey4: f64 = "PEY4", Finite;
        /// Camber² dependence of E_y.
        pey5: f64 = "PEY5", Finite;
        /// Peak cornering stiffness K_y/F_z0.
        pky1: f64 = "PKY1", Finite;
        /// Load at the K_y peak, per F_z0.
        pky2: f64 = "PKY2", Finite;
        /// Camber effect on K_y.
        pky3: f64 = "PKY3", Finite;
        /// Curvature of K_y versus load.
        pky4: f64 = "PKY4", Finite;
        /// Camber² effect on the K_y peak load.
        pky5: f64 = "PKY5", Finite;
        /// Camber stiffness K_yγ0/F_z.
        pky6: f64 = "PKY6", Finite;
        /// Load dependence of the camber stiffness.
        pky7: f64 = "PKY7", Finite;
        /// Horizontal shift S_Hy at F_z0.
        phy1: f64 = "PHY1", Finite;
        /// Load dependence of S_Hy.
        phy2: f64 = "PHY2", Finite;
        /// Camber effect on S_Hy (unused).
        phy3: f64 = "PHY3", Finite;
        /// Vertical shift S_Vy/F_z at F_z0.
        pvy1: f64 = "PVY1", Finite;
        /// Load dependence of S_Vy/F_z.
        pvy2: f64 = "PVY2", Finite;
        /// Camber shift S_Vyγ/F_z.
        pvy3: f64 = "PVY3", Finite;
        /// Load dependence of the camber shift.
        pvy4: f64 = "PVY4", Finite;
        /// Combined slip: base of B_yκ.
        rby1: f64 = "RBY1", Finite;
        /// Combined slip: α dependence of B_yκ.
        rby2: f64 = "RBY2", Finite;
        /// Combined slip: α shift in B_yκ.
        rby3: f64 = "RBY3", Finite;
        /// Combined slip: camber² dependence of B_yκ.
        rby4: f64 = "RBY4", Finite;
        /// Combined slip: shape C_yκ.
        rcy1: f64 = "RCY1", Finite;
        /// Combined slip: curvature E_yκ at F_z0.
        rey1: f64 = "REY1", Finite;
        /// Combined slip: load dependence of E_yκ.
        rey2: f64 = "REY2", Finite;
        /// Combined slip: shift S_Hyκ at F_z0.
        rhy1: f64 = "RHY1", Finite;
        /// Combined slip: load dependence of S_Hyκ.
        rhy2: f64 = "RHY2", Finite;
        /// κ-induced side force: base of D_Vyκ.
        rvy1: f64 = "RVY1", Finite;
        /// κ-induced side force: load dependence.
        rvy2: f64 = "RVY2", Finite;
        /// κ-induced side force: camber dependence.
        rvy3: f64 = "RVY3", Finite;
        /// κ-induced side force: α dependence.
        rvy4: f64 = "RVY4", Finite;
        /// κ-induced side force: shape.
        rvy5: f64 = "RVY5", Finite;
        /// κ-induced side force: κ stiffness (0 turns S_Vyκ off).
        rvy6: f64 = "RVY6", Finite;
        /// Relaxation-length coefficient (declared upstream, unused; OCD relaxes slip itself, §4.3).
        pty1: f64 = "PTY1", Finite;
        /// Relaxation-length coefficient (declared upstream, unused; OCD relaxes slip itself, §4.3).
        pty2: f64 = "PTY2", Finite;
        /// Inflation-pressure coefficient (declared upstream, unused).
        ppy1: f64 = "PPY1", Finite;
        /// Inflation-pressure coefficient (declared upstream, unused).
        ppy2: f64 = "PPY2", Finite;
        /// Inflation-pressure coefficient (declared upstream, unused).
        ppy3: f64 = "PPY3", Finite;
        /// Inflation-pressure coefficient (declared upstream, unused).
        ppy4: f64 = "PPY4", Finite;
        /// Inflation-pressure coefficient (declared upstream, unused).
        ppy5: f64 = "PPY5", Finite;
    }
}
