//! The (g̃, μ, v, a_x) grid: [`Range`]s, the [`Grid`] of four of them and its [`GridValues`].

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::model::FrictionAxles;
use crate::num::{linspace, linspace_value};

/// Largest grid a sweep accepts (runs).
pub const MAX_RUNS: usize = 1_000_000;

/// A `linspace(min, max, count)` range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (≥ 1).
    pub count: usize,
}

impl Range {
    /// `min:max:count`.
    pub const fn new(min: f64, max: f64, count: usize) -> Self {
        Self { min, max, count }
    }

    /// The one value `x` (`x:x:1`).
    pub const fn single(x: f64) -> Self {
        Self::new(x, x, 1)
    }

    /// Parses `min:max:count` or a single value `x`; `name` goes into the error message.
    pub fn parse(name: &str, text: &str) -> Result<Self> {
        let parts: Vec<&str> = text.split(':').collect();
        let number = |t: &str| {
            t.trim().parse::<f64>().map_err(|_| {
                Error::invalid(
                    name,
                    text,
                    format!("'{t}' is not a number; expected min:max:count or a single value"),
                )
            })
        };
        let range = match parts.as_slice() {
            [x] => Self::single(number(x)?),
            [a, b, n] => {
                let count = n.trim().parse::<usize>().map_err(|_| {
                    Error::invalid(
                        name,
                        text,
                        format!("count '{n}' is not a whole number >= 1"),
                    )
                })?;
                Self::new(number(a)?, number(b)?, count)
            }
            _ => {
                return Err(Error::invalid(
                    name,
                    text,
                    "expected min:max:count (e.g. 30:50:3) or a single value",
                ))
            }
        };
        // Quote the user's own text (e.g. `nan:1:3`), not the parsed numbers.
        range.validate(name).map_err(|e| match e {
            Error::InvalidParameter { name, allowed, .. } => Error::InvalidParameter {
                name,
                value: text.to_string(),
                allowed,
            },
            other => other,
        })?;
        Ok(range)
    }

    /// The range whose [`Range::values`] are exactly `values` (bit for bit): one value, or
    /// evenly spaced values as `numpy.linspace(first, last, count)` gives them. `name` goes
    /// into the error message.
    pub fn from_values(name: &str, values: &[f64]) -> Result<Self> {
        let text = || {
            let items: Vec<String> = values.iter().map(f64::to_string).collect();
            format!("[{}]", items.join(", "))
        };
        let (Some(&first), Some(&last)) = (values.first(), values.last()) else {
            return Err(Error::invalid(
                name,
                text(),
                "a list needs at least one value",
            ));
        };
        let range = Self::new(first, last, values.len());
        range.validate(name).map_err(|e| match e {
            Error::InvalidParameter { name, allowed, .. } => Error::InvalidParameter {
                name,
                value: text(),
                allowed,
            },
            other => other,
        })?;
        if range.values() != values {
            return Err(Error::invalid(
                name,
                text(),
                format!(
                    "a list must be evenly spaced, exactly as numpy.linspace({first}, {last}, {}) \
                     gives it (grids are min:max:count ranges); or give \"min:max:count\"",
                    values.len()
                ),
            ));
        }
        Ok(range)
    }

    /// Checks the range is finite, ordered and non-empty.
    pub fn validate(&self, name: &str) -> Result<()> {
        let text = format!("{}:{}:{}", self.min, self.max, self.count);
        if !(self.min.is_finite() && self.max.is_finite()) {
            return Err(Error::invalid(
                name,
                text,
                "min and max must be finite numbers",
            ));
        }
        if self.count == 0 {
            return Err(Error::invalid(name, text, "count must be >= 1"));
        }
        if self.min > self.max {
            return Err(Error::invalid(
                name,
                text,
                "min must not be greater than max",
            ));
        }
        if self.count == 1 && self.min != self.max {
            return Err(Error::invalid(
                name,
                text,
                "a count of 1 needs min == max (or give a single value)",
            ));
        }
        if self.count > 1 && self.min == self.max {
            return Err(Error::invalid(name, text, "min == max needs a count of 1"));
        }
        Ok(())
    }

    /// The values, as `numpy.linspace`.
    pub fn values(&self) -> Vec<f64> {
        linspace(self.min, self.max, self.count)
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.min, self.max, self.count)
    }
}

/// The (g̃, μ, v, a_x) grid. Run order: g̃ slowest, then μ, then v, a_x fastest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Grid {
    /// Total vertical acceleration g̃ [m/s²] (9.81 on a flat road).
    pub gz: Range,
    /// Friction scale μ [–] (> 0): the model's grip times μ (the validation model's a_max,
    /// the double-track model's λ on all four wheels). Default the single value 1.
    pub mu: Range,
    /// The tires μ applies to on the double-track model: `both` axles (the default),
    /// `front` or `rear` (the other axle keeps λ = 1). The validation model has one force
    /// limit, so it takes `both` only.
    pub mu_axles: FrictionAxles,
    /// Speed [m/s].
    pub v: Range,
    /// Longitudinal acceleration a_x [m/s²]; with `ax_adaptive_tol_mps2` > 0 the coarse
    /// starting set of the refinement.
    pub ax: Range,
    /// Insert a_x = 0 before the first positive value when it is missing (as the reference).
    pub insert_zero_ax: bool,
    /// Adaptive a_x refinement [m/s²]: 0 (the default) runs the a_x values as given; a
    /// tolerance > 0 refines every (g̃, μ, v) slice until both ends of its feasible a_x range
    /// are bracketed to within it and no point of the envelope deviates more than it from
    /// the chord of its neighbours (see [`crate::sweep`]).
    pub ax_adaptive_tol_mps2: f64,
}

impl Default for Grid {
    /// The reference default grid: v 30..50 in 3, g̃ 10..12 in 2, a_x −30..20 in 50 (+ 0),
    /// μ = 1, no refinement.
    fn default() -> Self {
        Self {
            gz: Range::new(10.0, 12.0, 2),
            mu: Range::single(1.0),
            mu_axles: FrictionAxles::Both,
            v: Range::new(30.0, 50.0, 3),
            ax: Range::new(-30.0, 20.0, 50),
            insert_zero_ax: true,
            ax_adaptive_tol_mps2: 0.0,
        }
    }
}

fn default_mu_values() -> Vec<f64> {
    vec![1.0]
}

/// The grid's values along each axis (for an adaptive grid, `ax` is the coarse set).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridValues {
    /// g̃ values [m/s²].
    pub gz: Vec<f64>,
    /// Friction scales μ [–] (older results without it read as `[1]`).
    #[serde(default = "default_mu_values")]
    pub mu: Vec<f64>,
    /// Speeds [m/s].
    pub v: Vec<f64>,
    /// a_x values [m/s²], with 0 inserted when asked.
    pub ax: Vec<f64>,
}

impl GridValues {
    /// Number of runs of the cube (without adaptive probes).
    pub fn len(&self) -> usize {
        self.slices() * self.ax.len()
    }

    /// Number of (g̃, μ, v) slices.
    pub fn slices(&self) -> usize {
        self.gz.len() * self.mu.len() * self.v.len()
    }

    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// (g̃, μ, v) of slice `slice` (index = i_gz · n_μ · n_v + i_μ · n_v + i_v), with a_x.
    pub fn slice_target(&self, slice: usize, ax_mps2: f64) -> crate::maneuver::Target {
        let nv = self.v.len();
        let nmu = self.mu.len();
        crate::maneuver::Target {
            gz_mps2: self.gz[slice / (nv * nmu)],
            mu: self.mu[(slice / nv) % nmu],
            v_mps: self.v[slice % nv],
            ax_mps2,
        }
    }

    /// (g̃, μ, v, a_x) of run `index` in grid order.
    pub fn target(&self, index: usize) -> crate::maneuver::Target {
        let nax = self.ax.len();
        self.slice_target(index / nax, self.ax[index % nax])
    }
}

/// The largest speed a grid may ask for [m/s]: no race car's QSS point lies beyond.
pub const V_MAX_MPS: f64 = 150.0;
/// The largest g̃ [m/s²] (10 g, where a simulation with accelerations of 10 g counts as
/// diverged).
pub const GZ_MAX_MPS2: f64 = 98.1;
/// The largest |a_x| [m/s²] (10 g, likewise).
pub const AX_MAX_MPS2: f64 = 98.1;
/// The largest friction scale μ.
pub const MU_MAX: f64 = 5.0;

impl Grid {
    /// Checks the ranges (within what any car reaches: [`V_MAX_MPS`], [`GZ_MAX_MPS2`],
    /// [`AX_MAX_MPS2`], [`MU_MAX`]), the refinement tolerance and the total size.
    pub fn validate(&self) -> Result<()> {
        self.gz.validate("grid.gz")?;
        self.mu.validate("grid.mu")?;
        self.v.validate("grid.v")?;
        self.ax.validate("grid.ax")?;
        if self.v.min <= 1.0 || self.v.max > V_MAX_MPS {
            return Err(Error::invalid(
                "grid.v",
                self.v,
                format!("speeds must be > 1 m/s and at most {V_MAX_MPS} m/s"),
            ));
        }
        if self.gz.min <= 0.0 || self.gz.max > GZ_MAX_MPS2 {
            return Err(Error::invalid(
                "grid.gz",
                self.gz,
                format!(
                    "g̃ must be > 0 m/s² (9.81 is a flat road) and at most {GZ_MAX_MPS2} m/s² (10 g)"
                ),
            ));
        }
        if self.ax.min < -AX_MAX_MPS2 || self.ax.max > AX_MAX_MPS2 {
            return Err(Error::invalid(
                "grid.ax",
                self.ax,
                format!("a_x must be within ±{AX_MAX_MPS2} m/s² (10 g)"),
            ));
        }
        if self.mu.min <= 0.0 || self.mu.max > MU_MAX {
            return Err(Error::invalid(
                "grid.mu",
                self.mu,
                format!(
                    "friction scales μ must be > 0 (1 = the model as parametrised) and at most {MU_MAX}"
                ),
            ));
        }
        let tol = self.ax_adaptive_tol_mps2;
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(Error::invalid(
                "grid.ax_adaptive_tol_mps2",
                tol,
                "must be a finite number >= 0 m/s² (0 = no adaptive refinement)",
            ));
        }
        let too_big = || {
            Error::invalid(
                "grid",
                format!(
                    "{} x {} x {} x {} runs",
                    self.gz.count, self.mu.count, self.v.count, self.ax.count
                ),
                format!("at most {MAX_RUNS} runs per sweep"),
            )
        };
        // Counted in u64 with checked products, without building the values: four counts of
        // 65,536 make 2⁶⁴ runs (and two make 2³² on wasm32), which must not wrap to 0.
        if [self.gz, self.mu, self.v, self.ax]
            .iter()
            .any(|r| r.count > MAX_RUNS)
            || self.run_count().is_none_or(|n| n > MAX_RUNS as u64)
        {
            return Err(too_big());
        }
        Ok(())
    }

    /// Number of runs of the cube (without adaptive probes), a_x = 0 included when it is
    /// inserted; `None` if it does not fit in a u64. Counted from the ranges alone, so it is
    /// cheap for any counts; meaningful for ranges that pass [`Range::validate`].
    pub fn run_count(&self) -> Option<u64> {
        [self.gz.count, self.mu.count, self.v.count, self.ax_count()]
            .iter()
            .try_fold(1u64, |n, &c| n.checked_mul(c as u64))
    }

    /// Number of a_x values: the range's count, plus one when a_x = 0 is inserted (exactly
    /// when [`Grid::values`] inserts it, found by bisection over the monotone values).
    fn ax_count(&self) -> usize {
        let Range { min, max, count } = self.ax;
        let inserts = self.insert_zero_ax
            && match count {
                0 => false,
                1 => min > 0.0,
                n => {
                    // Values 0..n-1 are i·step + min (non-decreasing in i), the last is max.
                    let at = |i: usize| linspace_value(min, max, n, i);
                    let first_non_negative = {
                        let (mut lo, mut hi) = (0, n - 1);
                        while lo < hi {
                            let mid = lo + (hi - lo) / 2;
                            if at(mid) < 0.0 {
                                lo = mid + 1;
                            } else {
                                hi = mid;
                            }
                        }
                        lo
                    };
                    let has_zero =
                        max == 0.0 || (first_non_negative < n - 1 && at(first_non_negative) == 0.0);
                    let has_positive = max > 0.0 || at(n - 2) > 0.0;
                    has_positive && !has_zero
                }
            };
        count + usize::from(inserts)
    }

    /// The grid's values, after [`Grid::validate`].
    pub fn values(&self) -> Result<GridValues> {
        self.validate()?;
        Ok(self.values_unchecked())
    }

    fn values_unchecked(&self) -> GridValues {
        let mut ax = self.ax.values();
        if self.insert_zero_ax && !ax.contains(&0.0) {
            if let Some(first_positive) = ax.iter().position(|&a| a > 0.0) {
                ax.insert(first_positive, 0.0);
            }
        }
        GridValues {
            gz: self.gz.values(),
            mu: self.mu.values(),
            v: self.v.values(),
            ax,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_from_its_values() {
        assert_eq!(
            Range::from_values("v", &[30.0, 40.0, 50.0]).unwrap(),
            Range::new(30.0, 50.0, 3)
        );
        assert_eq!(
            Range::from_values("v", &[9.81]).unwrap(),
            Range::single(9.81)
        );
        let ax = Range::new(-30.0, 20.0, 50);
        assert_eq!(Range::from_values("ax", &ax.values()).unwrap(), ax);
        for (bad, says) in [
            (&[][..], "invalid v = []: a list needs at least one value"),
            (
                &[30.0, 45.0, 50.0][..],
                "invalid v = [30, 45, 50]: a list must be evenly spaced",
            ),
            (
                &[50.0, 30.0][..],
                "invalid v = [50, 30]: min must not be greater than max",
            ),
            (
                &[f64::NAN][..],
                "invalid v = [NaN]: min and max must be finite",
            ),
        ] {
            let e = Range::from_values("v", bad).unwrap_err().to_string();
            assert!(e.starts_with(says), "{e}");
        }
    }

    #[test]
    fn default_grid_has_306_runs() {
        assert_eq!(Grid::default().values().unwrap().len(), 306);
    }

    #[test]
    fn zero_is_inserted_before_the_first_positive() {
        let g = Grid {
            ax: Range::new(-3.0, 3.0, 4),
            ..Grid::default()
        };
        assert_eq!(g.values().unwrap().ax, vec![-3.0, -1.0, 0.0, 1.0, 3.0]);
        let g = Grid {
            ax: Range::new(-3.0, -1.0, 3),
            ..Grid::default()
        };
        assert_eq!(g.values().unwrap().ax.len(), 3);
    }

    #[test]
    fn ranges_parse_and_refuse() {
        assert_eq!(
            Range::parse("--ax", "-30:20:50").unwrap(),
            Range::new(-30.0, 20.0, 50)
        );
        assert_eq!(Range::parse("--v", "40").unwrap(), Range::single(40.0));
        for bad in [
            "50:30:3", "nan:1:3", "1:2:0", "1:2", "a", "1:2:x", "inf:1:2",
        ] {
            let e = Range::parse("--v", bad).unwrap_err().to_string();
            assert!(
                e.contains("--v") && e.contains(bad.split(':').next().unwrap()),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn huge_grids_are_refused() {
        let g = Grid {
            ax: Range::new(-30.0, 20.0, 1000),
            v: Range::new(10.0, 90.0, 1000),
            ..Grid::default()
        };
        assert!(g.validate().unwrap_err().to_string().contains("1000000"));
    }

    #[test]
    fn run_counts_do_not_wrap_and_match_the_built_values() {
        // 65,536⁴ = 2⁶⁴ runs wrapped to 0 (and panicked with overflow checks); 65,536² = 2³²
        // wraps a 32-bit usize (wasm32). Both must be refused, naming the counts.
        let n = 65_536;
        let four = Grid {
            gz: Range::new(9.0, 10.0, n),
            mu: Range::new(0.5, 1.0, n),
            v: Range::new(2.0, 3.0, n),
            ax: Range::new(-1.0, 0.0, n),
            ..Grid::default()
        };
        assert_eq!(four.run_count(), None);
        let e = four.validate().unwrap_err().to_string();
        assert!(
            e.contains("65536 x 65536 x 65536 x 65536") && e.contains("at most 1000000 runs"),
            "{e}"
        );
        let two = Grid {
            gz: Range::single(9.81),
            mu: Range::single(1.0),
            v: Range::new(2.0, 3.0, n),
            ax: Range::new(-1.0, 0.0, n),
            ..Grid::default()
        };
        assert_eq!(two.run_count(), Some(1 << 32));
        let e = two.validate().unwrap_err().to_string();
        assert!(e.contains("1 x 1 x 65536 x 65536"), "{e}");
        // The count with the inserted a_x = 0 is the length of the built values.
        for (min, max, count) in [
            (-30.0, 20.0, 50),
            (-3.0, 3.0, 7),
            (-3.0, 3.0, 4),
            (-3.0, -1.0, 3),
            (0.0, 5.0, 6),
            (-5.0, 0.0, 6),
            (1.0, 5.0, 3),
            (2.0, 2.0, 1),
            (0.0, 0.0, 1),
            (-2.0, -2.0, 1),
            (-0.3, 0.6, 10),
            (-0.1, 0.2, 4),
            (-25.0, 15.0, 11),
            (-1.0, 1.0, 65_536),
            (-1.0, 1.0, 65_537),
        ] {
            for insert_zero_ax in [true, false] {
                let g = Grid {
                    ax: Range::new(min, max, count),
                    insert_zero_ax,
                    ..Grid::default()
                };
                let built = g.values_unchecked().len() as u64;
                assert_eq!(g.run_count(), Some(built), "{min}:{max}:{count}");
            }
        }
    }
}
