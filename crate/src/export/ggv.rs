//! TUMFTM's 2-D ggv files (`global_racetrajectory_optimization`, `trajectory_planning_helpers`
//! `import_veh_dyn_info`, the CommonRoad raceline planner).
//!
//! - [`GGV_FILE`]: header [`GGV_HEADER`], then `v_mps,ax_max_mps2,ay_max_mps2` per speed;
//! - [`MACHINES_FILE`]: header [`MACHINES_HEADER`], then `v_mps,ax_max_machines_mps2`.
//!
//! Both come from **one** g̃ slice, the grid's g̃ nearest to 9.81 m/s² (a flat road); a second
//! comment line in each file says which g̃ it is. The readers use
//! `np.loadtxt(comments='#', delimiter=',')`, so comment lines are skipped, and check
//! v ≥ 0, 0 ≤ a_x,max, a_y,max ≤ 50 and 0 ≤ a_x,max,machines ≤ 20 m/s² (older versions of
//! `import_veh_dyn_info` allow only 20 in `ggv.csv` too). Values outside these ranges are
//! refused here rather than written into a file the reader rejects.
//!
//! For each speed of the grid, from the feasible runs of that slice (velocity-frame a_y,
//! [`RunResult::ay_corr_mps2`](crate::maneuver::RunResult)):
//!
//! - `ax_max_mps2` = |a_x,min|, the braking limit: minus the most negative feasible a_x;
//! - `ay_max_mps2` = the largest a_y of any feasible run;
//! - `ax_max_machines_mps2` = the largest feasible a_x.
//!
//! # How this maps onto the planner's conventions
//!
//! The TUMFTM planner treats the file as **tire-only** limits: one a_x,max for braking and
//! accelerating alike, combined with a_y by a_x = a_x,max (1 − (a_y/a_y,max)^p)^(1/p) with p
//! from its own config, plus the powertrain limit `ax_max_machines`, and it **adds the
//! aerodynamic drag itself** (its `dragcoeff`·v²/m decelerates the car on top of the tire
//! force).
//!
//! gggv's a_x is not a tire force: it is the emulated inertial a_x, the acceleration the car
//! actually achieves, while the speed PID supplies whatever drive or brake torque holds v
//! against the model's own drag. The QSS limits are therefore **net of drag**: at speed v with
//! a drag deceleration d(v), |a_x,min| = tire braking + d(v) and the largest a_x = drive
//! limit − d(v) (the validation model, tire circle 20 and d = 2: |a_x,min| = 22,
//! a_x,max = 18). Read with the planner's drag switched on, the drag would count twice:
//! braking d(v) too strong and acceleration d(v) too weak. Use these files with the
//! planner's drag coefficient set to 0, so that its acceleration equals gggv's net a_x; gggv
//! cannot split the drag out itself, since it sees the vehicle model only as a black box.
//! Because the format has one a_x,max for both sides, the braking limit also scales the
//! accelerating side of the planner's envelope; `ax_max_machines` caps only the straight-line
//! part of it. Mu scaling (`mue`) is applied by the reader.

use std::fmt::Write as _;

use super::slices::{self, num, Frame};
use crate::error::{Error, Result};
use crate::num::max_of;
use crate::sweep::SweepResult;

/// The ggv file, relative to the export folder.
pub const GGV_FILE: &str = "ggv.csv";
/// The powertrain-limit file, relative to the export folder.
pub const MACHINES_FILE: &str = "ax_max_machines.csv";
/// First line of [`GGV_FILE`].
pub const GGV_HEADER: &str = "# v_mps,ax_max_mps2,ay_max_mps2";
/// First line of [`MACHINES_FILE`].
pub const MACHINES_HEADER: &str = "# v_mps,ax_max_machines_mps2";
/// The reader's upper bound on `ax_max_mps2` and `ay_max_mps2` [m/s²].
pub const MAX_TIRE_MPS2: f64 = 50.0;
/// The reader's upper bound on `ax_max_machines_mps2` [m/s²].
pub const MAX_MACHINES_MPS2: f64 = 20.0;

/// One speed of the ggv files.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GgvRow {
    /// Speed [m/s].
    pub v_mps: f64,
    /// Braking limit |a_x,min| [m/s²] (net of drag, see the module docs).
    pub ax_max_mps2: f64,
    /// Largest velocity-frame a_y [m/s²].
    pub ay_max_mps2: f64,
    /// Largest feasible a_x [m/s²] (net of drag).
    pub ax_max_machines_mps2: f64,
}

/// The content of both files.
#[derive(Clone, Debug, PartialEq)]
pub struct Ggv {
    /// The g̃ of the slice [m/s²]: the grid's g̃ nearest to 9.81.
    pub gz_mps2: f64,
    /// One row per speed, in the grid's (increasing) order.
    pub rows: Vec<GgvRow>,
}

impl Ggv {
    /// The comment line naming the slice (ASCII only: the reader may decode it as latin-1).
    fn slice_comment(&self) -> String {
        format!(
            "# gggv: g-g slice at gt_mps2 = {} (the grid's gt nearest to 9.81); \
             net QSS limits with the drag at each v already in them",
            num(self.gz_mps2)
        )
    }

    /// `ggv.csv`.
    pub fn ggv_csv(&self) -> String {
        let mut s = format!("{GGV_HEADER}\n{}\n", self.slice_comment());
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{},{},{}",
                num(r.v_mps),
                num(r.ax_max_mps2),
                num(r.ay_max_mps2)
            );
        }
        s
    }

    /// `ax_max_machines.csv`.
    pub fn machines_csv(&self) -> String {
        let mut s = format!("{MACHINES_HEADER}\n{}\n", self.slice_comment());
        for r in &self.rows {
            let _ = writeln!(s, "{},{}", num(r.v_mps), num(r.ax_max_machines_mps2));
        }
        s
    }
}

/// The ggv content of `result`'s flat-road slice. Refuses a speed without a feasible run,
/// without a feasible a_x ≤ 0 or a_x ≥ 0, and limits outside the reader's ranges.
pub fn ggv(result: &SweepResult) -> Result<Ggv> {
    let sl = slices::check(result)?;
    let g = &result.grid;
    let i_g = slices::flat_road_index(&g.gz);
    let gz = g.gz[i_g];
    let mut rows = Vec::with_capacity(g.v.len());
    for (i_v, &v) in g.v.iter().enumerate() {
        let pts = slices::feasible_points(sl.slice(i_g, i_v), Frame::Velocity);
        let refuse = |why: String| {
            Error::invalid("ggv-csv slice", format!("v = {v} m/s, g̃ = {gz} m/s²"), why)
        };
        let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
            return Err(refuse(
                "it has no feasible run; every speed needs feasible runs at a_x <= 0 and \
                 a_x >= 0"
                    .into(),
            ));
        };
        if first.0 > 0.0 {
            return Err(refuse(format!(
                "its most negative feasible a_x is {} m/s²; the braking limit needs a \
                 feasible a_x <= 0 (widen the a_x grid)",
                first.0
            )));
        }
        if last.0 < 0.0 {
            return Err(refuse(format!(
                "its largest feasible a_x is {} m/s²; ax_max_machines must be >= 0 (the car \
                 must hold this speed)",
                last.0
            )));
        }
        let ay_max = max_of(0.0, pts.iter().map(|p| p.1));
        let row = GgvRow {
            v_mps: v,
            ax_max_mps2: -first.0,
            ay_max_mps2: ay_max,
            ax_max_machines_mps2: last.0,
        };
        for (name, value, max) in [
            ("ax_max_mps2", row.ax_max_mps2, MAX_TIRE_MPS2),
            ("ay_max_mps2", row.ay_max_mps2, MAX_TIRE_MPS2),
            (
                "ax_max_machines_mps2",
                row.ax_max_machines_mps2,
                MAX_MACHINES_MPS2,
            ),
        ] {
            if value > max {
                return Err(refuse(format!(
                    "{name} = {value} m/s² is above the reader's limit of {max} m/s²"
                )));
            }
        }
        rows.push(row);
    }
    Ok(Ggv { gz_mps2: gz, rows })
}

/// Both files: (path relative to the export folder, bytes).
pub(crate) fn files(result: &SweepResult) -> Result<Vec<(String, Vec<u8>)>> {
    let g = ggv(result)?;
    Ok(vec![
        (GGV_FILE.into(), g.ggv_csv().into_bytes()),
        (MACHINES_FILE.into(), g.machines_csv().into_bytes()),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_layout() {
        let g = Ggv {
            gz_mps2: 9.81,
            rows: vec![GgvRow {
                v_mps: 30.0,
                ax_max_mps2: 21.5,
                ay_max_mps2: 19.99,
                ax_max_machines_mps2: 17.5,
            }],
        };
        let csv = g.ggv_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], GGV_HEADER);
        assert!(lines[1].starts_with("# gggv: g-g slice at gt_mps2 = 9.81 "));
        assert_eq!(lines[2], "30,21.5,19.99");
        assert_eq!(g.machines_csv().lines().nth(2), Some("30,17.5"));
    }
}
