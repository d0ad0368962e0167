//! The piecewise-linear table of spec §6.1, with linear extrapolation at both ends.

/// A validated table: breakpoints strictly increasing, at least two, values of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    x: Vec<f64>,
    y: Vec<f64>,
    /// The first segment's x₀, y₀, x₁ − x₀, y₁ − y₀: the whole table when it has two points
    /// (every table of the built-in parameter sets), evaluated without a search.
    first: [f64; 4],
}

impl Table {
    /// Builds a table from columns already checked by the parameter validation.
    pub fn new(x: &[f64], y: &[f64]) -> Self {
        debug_assert!(x.len() >= 2 && x.len() == y.len());
        Self {
            x: x.to_vec(),
            y: y.to_vec(),
            first: [x[0], y[0], x[1] - x[0], y[1] - y[0]],
        }
    }

    /// interp(v) of spec §6.1: segment k = 0 below the first breakpoint, n − 2 above the last,
    /// else the segment ending at the first breakpoint ≥ v; linear in that segment.
    #[inline(always)]
    pub fn eval(&self, v: f64) -> f64 {
        if self.x.len() == 2 {
            let [x0, y0, dx, dy] = self.first;
            y0 + (v - x0) / dx * dy
        } else {
            self.eval_searched(v)
        }
    }

    /// [`Table::eval`] with the segment searched.
    #[inline(never)]
    fn eval_searched(&self, v: f64) -> f64 {
        let (xp, fp) = (&self.x, &self.y);
        let n = xp.len();
        // First index j with xp[j] >= v (0 for NaN, which then propagates).
        let j = xp.partition_point(|&p| p < v);
        let k = if j == 0 {
            0
        } else if j == n {
            n - 2
        } else {
            j - 1
        };
        fp[k] + (v - xp[k]) / (xp[k + 1] - xp[k]) * (fp[k + 1] - fp[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_extrapolates_linearly() {
        let two = Table::new(&[0.0, 10.0], &[1.0, 2.0]);
        assert_eq!(two.eval(5.0), 1.5);
        assert_eq!(two.eval(-10.0), 0.0);
        assert!(two.eval(f64::NAN).is_nan());
        let t = Table::new(&[0.0, 10.0, 20.0], &[1.0, 2.0, 0.0]);
        assert_eq!(t.eval(5.0), 1.5);
        assert_eq!(t.eval(10.0), 2.0);
        assert_eq!(t.eval(15.0), 1.0);
        assert_eq!(t.eval(-10.0), 0.0);
        assert_eq!(t.eval(30.0), -2.0);
        assert!(t.eval(f64::NAN).is_nan());
    }
}
