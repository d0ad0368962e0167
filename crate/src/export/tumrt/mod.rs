//! The polar NPY set of the TUM 3-D racing-line planners (`GGManager` in
//! `TUMRT/online_3D_racing_line_planning` and `TUMRT/sampling_based_3D_local_planning`).
//!
//! Two folders, [`VELOCITY_DIR`] (a_y = [`RunResult::ay_corr_mps2`](crate::maneuver::RunResult),
//! orthogonal to the velocity) and [`VEHICLE_DIR`] (a_y = `ay_body_mps2`, body axes), each with
//! the [`FILES`]: all `<f8`, C order,
//!
//! | file | shape | content |
//! |---|---|---|
//! | `v_list.npy` | (N_V,) | the grid's speeds [m/s] |
//! | `g_list.npy` | (N_g,) | the grid's g̃ [m/s²] |
//! | `alpha_list.npy` | (N_α,) | α = atan2(a_x, a_y) \[rad\], `linspace(−π, π, 250)` |
//! | `rho.npy` | (N_V, N_g, N_α) | boundary radius ρ(α) = hypot(a_x, a_y) [m/s²] |
//! | `gg_exponent.npy` | (N_V, N_g) | diamond exponent p ∈ [1, 2] |
//! | `ax_min.npy` | (N_V, N_g) | diamond braking limit a_x,min < 0 [m/s²] |
//! | `ax_max.npy` | (N_V, N_g) | diamond engine cap a_x,max ≥ 0 [m/s²] |
//! | `ay_max.npy` | (N_V, N_g) | diamond lateral limit a_y,max > 0 [m/s²] |
//!
//! a_x is the commanded (emulated) a_x in both frames, as the paper's side-slip correction
//! treats it; only a_y differs between the folders.
//!
//! # From the Cartesian QSS result to ρ(α)
//!
//! For each (v, g̃) slice, the feasible runs (understeer or oversteer) give points
//! (a_x,i, a_y,i ≥ 0), sorted by a_x; infeasible and failed runs are left out, so the envelope
//! joins their feasible neighbours. The envelope is the polygon
//!
//! ```text
//! (a_x,1, 0) → (a_x,1, a_y,1) → … → (a_x,n, a_y,n) → (a_x,n, 0) → mirror image in −a_y → back
//! ```
//!
//! i.e. the points joined in a_x order by straight lines, **closed to a_y = 0 at the ends of the
//! feasible a_x range** (the QSS result says nothing beyond the last feasible a_x, so the
//! boundary there is the vertical edge down to the a_x axis), and mirrored to −a_y.
//! ρ(α) is the distance from the origin to this polygon along the ray at α
//! (the ray's point is (a_x, a_y) = ρ·(sin α, cos α)). It is computed exactly for the polygon,
//! not by interpolating ρ linearly between the points' angles: along a straight edge ρ is
//! convex in α, so that would bulge outwards past the edges and over-state the grip.
//!
//! When the origin is strictly inside and the upper boundary a_y(a_x) is concave (as a
//! friction-limited envelope is), the polygon is star-shaped about the origin and every ray
//! crosses it once. For any other shape the ray may cross it several times: ρ(α) is then the
//! **first** crossing, i.e. ρ describes the largest region that is star-shaped about the
//! origin and contained in the envelope. This only ever under-states the grip, which is the
//! safe side for a planner.
//!
//! The origin must not be outside: each slice needs a feasible braking point (a_x < 0),
//! a feasible point at a_x ≥ 0 (the car can hold its speed) and a_y > 0 at a_x = 0
//! (interpolated). A slice whose largest feasible a_x is exactly 0 (a car at its top speed)
//! has the origin **on** the boundary: ρ(α) is then 0 for every α that points into a_x > 0
//! (0 < α < π), which is what the car can do; the diamond's a_x,max becomes 0 there. Any
//! other slice (no feasible point, no braking point, no point at a_x ≥ 0, a_y = 0 at
//! a_x = 0) is refused with an [`Error`] naming the slice.
//!
//! # The diamond fit
//!
//! See [`fit_diamond`].
//!
//! # What the loader needs
//!
//! `GGManager` prepends v = 0 and g̃ = 0 itself and interpolates ρ linearly over (v, g̃, α), so
//! both lists must be finite, start above 0 and increase strictly. It builds the g̃ = 0 row
//! from the second g̃ (`rho_list[0, 1]`), so a set needs at least two g̃ values, and gggv also
//! asks for at least two speeds (a g-g-g-v set needs a v axis to interpolate over). Grids
//! that break any of this are refused with an [`Error`] saying what is allowed.

mod diamond;
mod envelope;

use std::f64::consts::PI;

pub use diamond::{fit_angles, fit_diamond, Diamond, N_FIT};
pub use envelope::Envelope;

use super::npy::f64_array;
use super::slices::{self, Frame};
use crate::error::{Error, Result};
use crate::num::linspace;
use crate::sweep::SweepResult;

/// Folder of the velocity-frame set, relative to the export folder.
pub const VELOCITY_DIR: &str = "tumrt/velocity_frame";
/// Folder of the vehicle-frame set, relative to the export folder.
pub const VEHICLE_DIR: &str = "tumrt/vehicle_frame";
/// The files of each folder, in the order they are written.
pub const FILES: [&str; 8] = [
    "v_list.npy",
    "g_list.npy",
    "alpha_list.npy",
    "rho.npy",
    "gg_exponent.npy",
    "ax_min.npy",
    "ax_max.npy",
    "ay_max.npy",
];
/// Number of polar angles N_α, as the published generator (`linspace(−π, π, 250)`).
pub const N_ALPHA: usize = 250;

/// The polar angles α of `alpha_list.npy` \[rad\]: `numpy.linspace(−π, π, 250)`, bit for bit.
pub fn alpha_list() -> Vec<f64> {
    linspace(-PI, PI, N_ALPHA)
}

/// One frame's polar set, as written to its folder.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarSet {
    /// Speeds [m/s], strictly increasing, > 0.
    pub v_list: Vec<f64>,
    /// g̃ [m/s²], strictly increasing, > 0.
    pub g_list: Vec<f64>,
    /// α \[rad\], [`alpha_list`].
    pub alpha_list: Vec<f64>,
    /// ρ [m/s²], shape (N_V, N_g, N_α), C order: index (i_v·N_g + i_g)·N_α + i_α.
    pub rho: Vec<f64>,
    /// The diamond of each slice, shape (N_V, N_g), C order: index i_v·N_g + i_g.
    pub diamonds: Vec<Diamond>,
}

impl PolarSet {
    /// The eight files of the set: (file name, bytes), in [`FILES`] order.
    pub fn to_npy(&self) -> Result<Vec<(&'static str, Vec<u8>)>> {
        let (nv, ng, na) = (self.v_list.len(), self.g_list.len(), self.alpha_list.len());
        let field = |f: fn(&Diamond) -> f64| self.diamonds.iter().map(f).collect::<Vec<_>>();
        let arrays: [(&'static str, Vec<usize>, Vec<f64>); 8] = [
            (FILES[0], vec![nv], self.v_list.clone()),
            (FILES[1], vec![ng], self.g_list.clone()),
            (FILES[2], vec![na], self.alpha_list.clone()),
            (FILES[3], vec![nv, ng, na], self.rho.clone()),
            (FILES[4], vec![nv, ng], field(|d| d.gg_exponent)),
            (FILES[5], vec![nv, ng], field(|d| d.ax_min_mps2)),
            (FILES[6], vec![nv, ng], field(|d| d.ax_max_mps2)),
            (FILES[7], vec![nv, ng], field(|d| d.ay_max_mps2)),
        ];
        arrays
            .into_iter()
            .map(|(name, shape, data)| Ok((name, f64_array(name, &shape, &data)?)))
            .collect()
    }
}

/// Checks that an axis can be a list of the set: ≥ 2 finite values, > 0, strictly increasing.
/// `why_two` says why one value is not enough.
fn check_list(name: &str, values: &[f64], what: &str, why_two: &str) -> Result<()> {
    let text = || {
        let v: Vec<String> = values.iter().map(|x| x.to_string()).collect();
        format!("[{}]", v.join(", "))
    };
    if values.len() < 2 {
        return Err(Error::invalid(
            name,
            text(),
            format!("the tumrt export needs at least 2 {what}: {why_two}"),
        ));
    }
    let ok =
        values.iter().all(|v| v.is_finite() && *v > 0.0) && values.windows(2).all(|w| w[0] < w[1]);
    if !ok {
        return Err(Error::invalid(
            name,
            text(),
            format!(
                "the tumrt export needs finite {what} > 0 in strictly increasing order \
                 (the planners' loader prepends 0 itself)"
            ),
        ));
    }
    Ok(())
}

/// The polar set of `result` in `frame`. Refuses (with an [`Error`] saying what is wrong and
/// what is allowed) grids with fewer than 2 speeds or g̃ values, values ≤ 0 or not strictly
/// increasing, and any slice whose envelope does not enclose the origin (module docs).
pub fn polar_set(result: &SweepResult, frame: Frame) -> Result<PolarSet> {
    let sl = slices::check(result)?;
    let g = &result.grid;
    check_list(
        "grid.v",
        &g.v,
        "speeds",
        "a g-g-g-v set needs a speed axis for the planners to interpolate over",
    )?;
    check_list(
        "grid.gz",
        &g.gz,
        "g̃ values",
        "the planners' loader builds its g̃ = 0 row from the second g̃ (rho_list[0, 1])",
    )?;
    let alpha = alpha_list();
    let (nv, ng) = (g.v.len(), g.gz.len());
    let mut rho = Vec::with_capacity(nv * ng * N_ALPHA);
    let mut diamonds = Vec::with_capacity(nv * ng);
    for i_v in 0..nv {
        for i_g in 0..ng {
            let points = slices::feasible_points(sl.slice(i_g, i_v), frame);
            let env = Envelope::build(&points).map_err(|why| {
                Error::invalid(
                    "tumrt slice",
                    format!(
                        "v = {} m/s, g̃ = {} m/s² ({} frame)",
                        g.v[i_v],
                        g.gz[i_g],
                        match frame {
                            Frame::Velocity => "velocity",
                            Frame::Vehicle => "vehicle",
                        }
                    ),
                    format!(
                        "{why}; every (v, g̃) needs feasible runs at some a_x < 0 and some \
                         a_x >= 0 with a_y > 0 at a_x = 0, so that its envelope encloses the \
                         origin (widen the a_x grid, or drop this v or g̃)"
                    ),
                )
            })?;
            let start = rho.len();
            rho.extend(alpha.iter().map(|&a| env.rho(a)));
            diamonds.push(fit_diamond(&alpha, &rho[start..]));
        }
    }
    Ok(PolarSet {
        v_list: g.v.clone(),
        g_list: g.gz.clone(),
        alpha_list: alpha,
        rho,
        diamonds,
    })
}

/// Both folders: (path relative to the export folder, bytes), velocity frame first.
pub(crate) fn files(result: &SweepResult) -> Result<Vec<(String, Vec<u8>)>> {
    let mut out = Vec::with_capacity(2 * FILES.len());
    for (dir, frame) in [
        (VELOCITY_DIR, Frame::Velocity),
        (VEHICLE_DIR, Frame::Vehicle),
    ] {
        for (name, bytes) in polar_set(result, frame)?.to_npy()? {
            out.push((format!("{dir}/{name}"), bytes));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::FRAC_PI_2;

    use super::*;

    #[test]
    fn alpha_list_is_numpy_linspace() {
        let a = alpha_list();
        assert_eq!(a.len(), 250);
        assert_eq!(a[0], -PI);
        assert_eq!(a[249], PI);
        // Values printed by numpy 2.4: np.linspace(-np.pi, np.pi, 250)[[1, 124]] and
        // np.linspace(-np.pi / 2, np.pi / 2, 200)[100].
        assert_eq!(a[1], -3.116358977657345);
        assert_eq!(a[124], -0.01261683796622437);
        let f = fit_angles();
        assert_eq!((f.len(), f[0], f[199]), (200, -FRAC_PI_2, FRAC_PI_2));
        assert_eq!(f[100], 0.007893448878366405);
    }
}
