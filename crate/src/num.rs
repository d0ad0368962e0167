//! Small numeric helpers whose results do not depend on the target.
//!
//! `f64::min`/`max` may return either zero when comparing +0 and −0, and the choice can
//! differ between native code and wasm. These helpers pick by plain comparisons, so the
//! sign of every zero is the same everywhere.

/// `max(x, 0)` returning +0 for every non-positive `x` (and for NaN).
#[inline]
pub fn max0(x: f64) -> f64 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}

/// The largest of `init` and `values` by plain `>` comparisons (first of equals kept, NaN
/// values skipped), so the sign of a zero does not depend on the target.
pub fn max_of(init: f64, values: impl IntoIterator<Item = f64>) -> f64 {
    values
        .into_iter()
        .fold(init, |m, v| if v > m { v } else { m })
}

/// The smallest of `init` and `values` by plain `<` comparisons (first of equals kept, NaN
/// values skipped), so the sign of a zero does not depend on the target.
pub fn min_of(init: f64, values: impl IntoIterator<Item = f64>) -> f64 {
    values
        .into_iter()
        .fold(init, |m, v| if v < m { v } else { m })
}

/// (min, max) of `values` by [`min_of`] and [`max_of`]; (+∞, −∞) when there are none.
pub fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (min_of(lo, [x]), max_of(hi, [x]))
        })
}

/// `numpy.interp(x, xp, fp)`: linear interpolation over increasing `xp`, held constant
/// outside it. The tumrt diamond fit reads ρ between the `alpha_list` angles with it, as the
/// planners' fit does.
pub fn interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    let n = xp.len();
    if n == 0 {
        return f64::NAN;
    }
    if x <= xp[0] {
        return fp[0];
    }
    if x >= xp[n - 1] {
        return fp[n - 1];
    }
    // First index with xp[k] > x; then xp[k − 1] <= x < xp[k].
    let k = xp.partition_point(|&v| v <= x);
    let (x0, x1, f0, f1) = (xp[k - 1], xp[k], fp[k - 1], fp[k]);
    let slope = (f1 - f0) / (x1 - x0);
    slope * (x - x0) + f0
}

/// `numpy.linspace(min, max, count)`: `min + i·step`, the last value exactly `max`.
pub fn linspace(min: f64, max: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![min],
        n => {
            let step = (max - min) / (n - 1) as f64;
            let mut v: Vec<f64> = (0..n).map(|i| i as f64 * step + min).collect();
            v[n - 1] = max;
            v
        }
    }
}

/// Value `i` of [`linspace`]`(min, max, count)` without building the others (the same bits).
pub fn linspace_value(min: f64, max: f64, count: usize, i: usize) -> f64 {
    if count < 2 {
        min
    } else if i + 1 == count {
        max
    } else {
        i as f64 * ((max - min) / (count - 1) as f64) + min
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linspace_matches_numpy() {
        assert_eq!(linspace(30.0, 50.0, 3), vec![30.0, 40.0, 50.0]);
        assert_eq!(linspace(5.0, 9.0, 1), vec![5.0]);
        let ax = linspace(-30.0, 20.0, 50);
        // numpy.linspace(-30, 20, 50)[47] == 17.95918367346939
        assert_eq!(ax[47], 17.95918367346939);
        assert_eq!(ax[49], 20.0);
    }

    #[test]
    fn linspace_value_is_linspace_elementwise() {
        for (min, max, n) in [
            (-30.0, 20.0, 50),
            (-0.3, 0.6, 10),
            (5.0, 5.0, 1),
            (0.0, 1.0, 2),
        ] {
            let all = linspace(min, max, n);
            for (i, x) in all.iter().enumerate() {
                assert_eq!(linspace_value(min, max, n, i).to_bits(), x.to_bits());
            }
        }
    }

    #[test]
    fn interp_matches_numpy() {
        let xp = [0.0, 1.0, 3.0];
        let fp = [10.0, 20.0, 0.0];
        assert_eq!(interp(-1.0, &xp, &fp), 10.0);
        assert_eq!(interp(0.5, &xp, &fp), 15.0);
        assert_eq!(interp(1.0, &xp, &fp), 20.0);
        assert_eq!(interp(2.0, &xp, &fp), 10.0);
        assert_eq!(interp(5.0, &xp, &fp), 0.0);
    }

    #[test]
    fn min_and_max_of_keep_the_first_of_equal_zeros() {
        assert!(max_of(0.0, [-0.0, -1.0]).is_sign_positive());
        assert!(max_of(-0.0, [0.0]).is_sign_negative());
        assert!(min_of(0.0, [-0.0]).is_sign_positive());
        assert_eq!(max_of(0.0, [2.0, f64::NAN, 3.0]), 3.0);
        assert_eq!(min_of(f64::INFINITY, [2.0, f64::NAN, -3.0]), -3.0);
    }

    #[test]
    fn max0_never_returns_negative_zero() {
        assert!(max0(-0.0).is_sign_positive());
        assert!(max0(-1.0).is_sign_positive());
        assert_eq!(max0(2.5), 2.5);
    }
}
