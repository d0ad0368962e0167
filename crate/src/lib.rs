//! # gggv: g-g-g-v diagrams by quasi-steady-state black-box simulation
//!
//! The pipeline, one module each:
//!
//! 1. [`setup`]: parameters, grid and manoeuvre settings, validated once; the model named
//!    through [`registry`], one entry per model;
//! 2. [`model`]: the black-box [`model::VehicleModel`] interface and the models behind it,
//!    integrated by [`integrate`]'s Dormand–Prince step;
//! 3. [`maneuver`]: one QSS ramp-steer run per (g̃, v, a_x);
//! 4. [`sweep`]: the grid, run in parallel, results in grid order;
//! 5. [`export`]: the result cube as CSV / JSON, and in the formats planners read (TUMRT
//!    polar NPY, TUMFTM ggv CSV, MLTS CSV, the reference layout).
//!
//! ```
//! use gggv::setup::{Range, Setup};
//!
//! let mut setup = Setup::default(); // validation model, reference default grid
//! setup.grid.v = Range::single(40.0);
//! setup.grid.gz = Range::single(9.81);
//! setup.grid.ax = Range::single(0.0);
//! let result = gggv::sweep::run_setup(&setup, &gggv::sweep::Hooks::default()).unwrap();
//! let ay = result.runs[0].ay_corr_mps2.unwrap();
//! assert!((ay - 396f64.sqrt()).abs() < 1e-9); // √(20² − 2²), the analytic answer
//! ```
//!
//! Everything is deterministic: every transcendental function goes through `libm`, so the same
//! setup gives the same bits for any thread count, natively and in wasm.

pub mod error;
pub mod export;
pub mod integrate;
pub mod maneuver;
pub mod model;
pub mod num;
pub mod registry;
pub mod setup;
pub mod share;
pub mod sweep;
pub mod verify;

pub use error::{Error, Result};
