//! The point-mass CSV of MLTS (`mlts-point-mass` on PyPI): header [`HEADER`] (`V,ax,ay`),
//! one row per envelope point, speeds in increasing order, and within each speed the points
//! ordered by atan2(a_x, a_y) — from braking (−π/2) through pure cornering (0) to
//! accelerating (+π/2). The reader uses |a_y| and needs at least three points per speed; it
//! applies its friction scale factors itself. It also fits cubic B-splines over V (casadi's
//! `bspline` interpolant, for the envelope radius and its centre), which need at least
//! [`MIN_SPEEDS`] speeds: fewer are refused here.
//!
//! Like [`ggv`](super::ggv), the file holds **one** g̃ slice: the grid's g̃ nearest to
//! 9.81 m/s² (a flat road), which [`Mlts::gz_mps2`] reports. The file has no comment line,
//! since a plain CSV reader would take it for data. a_y is the velocity-frame a_y
//! ([`RunResult::ay_corr_mps2`](crate::maneuver::RunResult)), a_x the commanded a_x.
//!
//! The points of a speed are its feasible runs, plus the envelope's closure at the ends of
//! the feasible a_x range, as in the [`tumrt`](super::tumrt) set: (a_x,min, 0) when
//! a_x,min < 0 and (a_x,max, 0) when a_x,max > 0 (not repeated where the end run itself has
//! a_y = 0). They tell the reader that the QSS result ends there, so that it does not
//! extrapolate past the last feasible a_x; the reader also takes the centre of its polar
//! envelope as the midpoint of the first and last point's a_x, i.e. of the feasible a_x
//! range (−2 m/s² for the validation model's circle, exactly its centre).

use std::fmt::Write as _;

use super::slices::{self, num, Frame};
use crate::error::{Error, Result};
use crate::sweep::SweepResult;

/// The file, relative to the export folder.
pub const FILE: &str = "mlts.csv";
/// The header line.
pub const HEADER: &str = "V,ax,ay";
/// Fewest points per speed the reader accepts.
pub const MIN_POINTS: usize = 3;
/// Fewest speeds the reader's cubic B-splines over V accept.
pub const MIN_SPEEDS: usize = 4;

/// One row of the file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MltsPoint {
    /// Speed [m/s].
    pub v_mps: f64,
    /// a_x [m/s²].
    pub ax_mps2: f64,
    /// |a_y| [m/s²].
    pub ay_mps2: f64,
}

/// The content of the file.
#[derive(Clone, Debug, PartialEq)]
pub struct Mlts {
    /// The g̃ of the slice [m/s²]: the grid's g̃ nearest to 9.81.
    pub gz_mps2: f64,
    /// The rows, in file order.
    pub points: Vec<MltsPoint>,
}

impl Mlts {
    /// `mlts.csv`.
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(32 * (self.points.len() + 1));
        s.push_str(HEADER);
        s.push('\n');
        for p in &self.points {
            let _ = writeln!(s, "{},{},{}", num(p.v_mps), num(p.ax_mps2), num(p.ay_mps2));
        }
        s
    }
}

/// The MLTS content of `result`'s flat-road slice. Refuses grids with fewer than
/// [`MIN_SPEEDS`] speeds and a speed with fewer than [`MIN_POINTS`] envelope points.
pub fn mlts(result: &SweepResult) -> Result<Mlts> {
    let sl = slices::check(result)?;
    let g = &result.grid;
    if g.v.len() < MIN_SPEEDS {
        let v: Vec<String> = g.v.iter().map(|x| x.to_string()).collect();
        return Err(Error::invalid(
            "grid.v",
            format!("[{}]", v.join(", ")),
            format!(
                "the mlts export needs at least {MIN_SPEEDS} speeds: the reader \
                 (mlts-point-mass) fits cubic B-splines over V"
            ),
        ));
    }
    let i_g = slices::flat_road_index(&g.gz);
    let gz = g.gz[i_g];
    let mut points = Vec::new();
    for (i_v, &v) in g.v.iter().enumerate() {
        let mut pts = slices::feasible_points(sl.slice(i_g, i_v), Frame::Velocity);
        if let (Some(&first), Some(&last)) = (pts.first(), pts.last()) {
            if first.0 < 0.0 && first.1 > 0.0 {
                pts.insert(0, (first.0, 0.0));
            }
            if last.0 > 0.0 && last.1 > 0.0 {
                pts.push((last.0, 0.0));
            }
        }
        if pts.len() < MIN_POINTS {
            return Err(Error::invalid(
                "mlts slice",
                format!("v = {v} m/s, g̃ = {gz} m/s²"),
                format!(
                    "it has {} envelope point(s) (feasible runs and the a_y = 0 ends); the \
                     reader needs at least {MIN_POINTS} per speed (widen the a_x grid)",
                    pts.len()
                ),
            ));
        }
        let mut keyed: Vec<(f64, (f64, f64))> = pts
            .into_iter()
            .map(|p| (libm::atan2(p.0, p.1), p))
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1 .0.total_cmp(&b.1 .0)));
        points.extend(keyed.into_iter().map(|(_, (ax, ay))| MltsPoint {
            v_mps: v,
            ax_mps2: ax,
            ay_mps2: ay,
        }));
    }
    Ok(Mlts {
        gz_mps2: gz,
        points,
    })
}

/// The file: (path relative to the export folder, bytes).
pub(crate) fn files(result: &SweepResult) -> Result<Vec<(String, Vec<u8>)>> {
    Ok(vec![(FILE.into(), mlts(result)?.to_csv().into_bytes())])
}
