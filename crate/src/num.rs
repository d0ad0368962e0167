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
    fn max0_never_returns_negative_zero() {
        assert!(max0(-0.0).is_sign_positive());
        assert!(max0(-1.0).is_sign_positive());
        assert_eq!(max0(2.5), 2.5);
    }
}
