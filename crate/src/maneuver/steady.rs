//! Is a signal steady? Block means and their differences.
//!
//! A rate alone cannot tell: at the turning point of a diverging trajectory the rate is zero.
//! [`Trend`] keeps the means of the last three blocks of a signal, so two successive changes
//! d₁, d₂ are known. A converging signal has changes that shrink (|d₂| < |d₁|) and what is
//! left of its motion is about d₂·ρ/(1 − ρ) with ρ = d₂/d₁ (Aitken's Δ²); a signal in the
//! bottleneck above a fold, or running away, has changes that stop shrinking or grow.

/// Block means kept for the mode fit ([`Trend::dominant_mode`]).
const HISTORY: usize = 10;
/// Largest relative residual of a one-mode fit that counts as one mode.
const ONE_MODE_RESIDUAL: f64 = 0.1;
/// Largest ratio per block of a mode whose endpoint is extrapolated ([`Trend::endpoint`]):
/// beyond it the rest of the motion is more than 49 times its last change.
const ENDPOINT_RHO: f64 = 0.98;

/// Means of the last blocks of `block` samples of one signal.
#[derive(Clone, Copy, Debug)]
pub(super) struct Trend {
    block: u64,
    inv_block: f64,
    n: u64,
    sum: f64,
    means: [f64; 3],
    blocks: u64,
    /// The last [`HISTORY`] block means, oldest first once full (a ring from `blocks`).
    history: [f64; HISTORY],
    /// (min, max) of the samples of the current block, and of the last complete one.
    range: (f64, f64),
    last_range: (f64, f64),
}

/// The slowest mode of a signal's motion, fitted to its block means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Mode {
    /// Ratio of successive changes of the dominant mode (> 1: it grows); its modulus for an
    /// oscillating pair.
    pub ratio: f64,
    /// Whether the dominant mode is real (not an oscillating pair).
    pub real: bool,
    /// Root-mean-square of the fit's residual over that of the changes (0: the changes follow
    /// the fitted modes exactly).
    pub residual: f64,
}

impl Trend {
    /// A trend over blocks of `block` samples (at least 1).
    pub fn new(block: u64) -> Self {
        let block = block.max(1);
        Self {
            block,
            inv_block: 1.0 / block as f64,
            n: 0,
            sum: 0.0,
            means: [0.0; 3],
            blocks: 0,
            history: [0.0; HISTORY],
            range: (f64::INFINITY, f64::NEG_INFINITY),
            last_range: (f64::INFINITY, f64::NEG_INFINITY),
        }
    }

    /// The spread (max − min) of the samples of the last complete block: a signal that
    /// oscillates within its blocks has steady block means but is not steady.
    pub fn spread(&self) -> f64 {
        self.last_range.1 - self.last_range.0
    }

    /// Adds a sample; `true` when it completed a block.
    #[inline]
    pub fn push(&mut self, x: f64) -> bool {
        self.sum += x;
        self.n += 1;
        self.range = (self.range.0.min(x), self.range.1.max(x));
        if self.n < self.block {
            return false;
        }
        self.last_range = self.range;
        self.range = (f64::INFINITY, f64::NEG_INFINITY);
        let mean = self.sum * self.inv_block;
        self.means = [self.means[1], self.means[2], mean];
        self.history[(self.blocks % HISTORY as u64) as usize] = mean;
        self.sum = 0.0;
        self.n = 0;
        self.blocks += 1;
        true
    }

    /// The dominant mode of the last [`HISTORY`] block means (`None` before they are known):
    /// the changes d_k are fitted by one mode, d_k = ρ d_{k−1}, or where one mode leaves
    /// more than a tenth of them unexplained, by two, d_k = a d_{k−1} + b d_{k−2}, whose
    /// characteristic roots are the modes' ratios (least squares, Prony's method).
    pub fn dominant_mode(&self) -> Option<Mode> {
        let x = self.window()?;
        let d: [f64; HISTORY - 1] = std::array::from_fn(|k| x[k + 1] - x[k]);
        let scale = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale == 0.0 || !scale.is_finite() {
            return None;
        }
        let d = d.map(|v| v / scale);
        let energy: f64 = d[2..].iter().map(|v| v * v).sum();
        if energy == 0.0 {
            return None;
        }
        // One mode.
        let (mut num, mut den) = (0.0, 0.0);
        for k in 2..d.len() {
            num += d[k] * d[k - 1];
            den += d[k - 1] * d[k - 1];
        }
        let rho = if den > 0.0 { num / den } else { 0.0 };
        let res1: f64 = (2..d.len()).map(|k| (d[k] - rho * d[k - 1]).powi(2)).sum();
        let one = Mode {
            ratio: rho.abs(),
            real: true,
            residual: (res1 / energy).sqrt(),
        };
        if one.residual <= ONE_MODE_RESIDUAL {
            return Some(one);
        }
        // Two modes: the normal equations of d_k = a d_{k−1} + b d_{k−2}.
        let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 2..d.len() {
            let (p, q) = (d[k - 1], d[k - 2]);
            s11 += p * p;
            s12 += p * q;
            s22 += q * q;
            r1 += d[k] * p;
            r2 += d[k] * q;
        }
        let det = s11 * s22 - s12 * s12;
        if det.abs() <= 1e-12 * s11 * s22 {
            return Some(one);
        }
        let a = (r1 * s22 - r2 * s12) / det;
        let b = (s11 * r2 - s12 * r1) / det;
        let res2: f64 = (2..d.len())
            .map(|k| (d[k] - a * d[k - 1] - b * d[k - 2]).powi(2))
            .sum();
        let disc = a * a + 4.0 * b;
        let (ratio, real) = if disc >= 0.0 {
            let r = disc.sqrt();
            (((a + r) / 2.0).abs().max(((a - r) / 2.0).abs()), true)
        } else {
            ((-b).sqrt(), false)
        };
        Some(Mode {
            ratio,
            real,
            residual: (res2 / energy).sqrt(),
        })
    }

    /// The last [`HISTORY`] block means, oldest first (`None` before they are known).
    fn window(&self) -> Option<[f64; HISTORY]> {
        if self.blocks < HISTORY as u64 {
            return None;
        }
        let start = (self.blocks % HISTORY as u64) as usize;
        Some(std::array::from_fn(|k| self.history[(start + k) % HISTORY]))
    }

    /// Where the signal ends if it decays as one real mode: the changes of the last
    /// [`HISTORY`] block means fitted by d_k = ρ d_{k−1} (least squares), and, when the fit
    /// explains them (residual at most [`ONE_MODE_RESIDUAL`]) with 0 < ρ ≤ [`ENDPOINT_RHO`],
    /// the last mean plus the geometric rest of the motion, d·ρ/(1 − ρ), d the fitted last
    /// change; with it, ρ. `None` otherwise (two modes, a growth, an oscillation, too few
    /// blocks).
    pub fn endpoint(&self) -> Option<(f64, f64)> {
        let x = self.window()?;
        let d: [f64; HISTORY - 1] = std::array::from_fn(|k| x[k + 1] - x[k]);
        let (mut num, mut den) = (0.0, 0.0);
        for k in 1..d.len() {
            num += d[k] * d[k - 1];
            den += d[k - 1] * d[k - 1];
        }
        if den <= 0.0 || !den.is_finite() {
            return None;
        }
        let rho = num / den;
        if !(rho > 0.0 && rho <= ENDPOINT_RHO) {
            return None;
        }
        let energy: f64 = d[1..].iter().map(|v| v * v).sum();
        let res: f64 = (1..d.len()).map(|k| (d[k] - rho * d[k - 1]).powi(2)).sum();
        if res > ONE_MODE_RESIDUAL * ONE_MODE_RESIDUAL * energy {
            return None;
        }
        let last = d[d.len() - 2] * rho;
        Some((x[HISTORY - 1] + last * rho / (1.0 - rho), rho))
    }

    /// The change of the block mean over the last `k` blocks (at most [`HISTORY`] − 1;
    /// `None` before they are known).
    pub fn change_over(&self, k: usize) -> Option<f64> {
        let x = self.window()?;
        let k = k.min(HISTORY - 1);
        Some(x[HISTORY - 1] - x[HISTORY - 1 - k])
    }

    /// Whether three blocks are complete (so two changes are known).
    pub fn ready(&self) -> bool {
        self.blocks >= 3
    }

    /// The last two changes of the block mean (d₁, d₂).
    pub fn changes(&self) -> (f64, f64) {
        (self.means[1] - self.means[0], self.means[2] - self.means[1])
    }

    /// The mean of the last complete block.
    pub fn last(&self) -> f64 {
        self.means[2]
    }

    /// Complete blocks so far.
    pub fn blocks(&self) -> u64 {
        self.blocks
    }

    /// How far the signal still moves if its changes keep shrinking as they did: |d₂| when
    /// they alternate in sign or d₁ is 0, |d₂|·ρ/(1 − ρ) for a shrink ratio ρ = d₂/d₁ in
    /// (0, 1), and ∞ when they do not shrink.
    pub fn remainder(&self) -> f64 {
        let (d1, d2) = self.changes();
        if d2 == 0.0 {
            return 0.0;
        }
        if d1 == 0.0 {
            return f64::INFINITY;
        }
        let rho = d2 / d1;
        if rho <= 0.0 {
            d2.abs()
        } else if rho < 1.0 {
            d2.abs() * rho / (1.0 - rho)
        } else {
            f64::INFINITY
        }
    }

    /// Steady within `tol`: three blocks known, the last change and the remainder both
    /// below `tol`.
    pub fn steady(&self, tol: f64) -> bool {
        self.ready() && self.changes().1.abs() < tol && self.remainder() < tol
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_decaying_exponential_is_steady_once_its_remainder_is_small() {
        // x(t) = 1 − e^{−t} in blocks of 1 s: the block means approach 1 geometrically with
        // ρ = e^{−1}, so Aitken's Δ² gives what is left of the last block's mean exactly.
        let mut t = Trend::new(100);
        let (mut sum, mut last_mean) = (0.0, 0.0);
        for k in 0..1500 {
            let x = 1.0 - (-(k as f64 + 0.5) * 0.01).exp();
            sum += x;
            if t.push(x) {
                last_mean = sum / 100.0;
                sum = 0.0;
            }
        }
        let left = 1.0 - last_mean;
        assert!(
            (t.remainder() - left).abs() < 1e-6 * left,
            "{} {left}",
            t.remainder()
        );
        assert!(t.steady(1e-5) && !t.steady(1e-7));
    }

    #[test]
    fn a_turning_point_is_not_steady() {
        // x = −(t − 1.5)²: the rate is 0 at t = 1.5, the changes grow afterwards.
        let mut t = Trend::new(10);
        for k in 0..40 {
            let time = k as f64 * 0.1;
            t.push(-(time - 1.5) * (time - 1.5));
        }
        assert!(t.ready());
        assert!(!t.steady(0.01));
        let (d1, d2) = t.changes();
        assert!(d1 * d2 > 0.0 && d2.abs() > d1.abs());
    }

    /// A growing exponential has a real dominant mode above 1; a decaying two-mode
    /// transient whose changes grow at first (the two modes of opposite sign) has modes
    /// below 1.
    #[test]
    fn the_dominant_mode_tells_growth_from_a_rising_transient() {
        let mut grow = Trend::new(1);
        let mut transient = Trend::new(1);
        for k in 0..12 {
            let t = k as f64 * 0.25;
            grow.push(1e-3 * (0.3 * t).exp());
            transient.push(1.0 - 2.0 * (-0.5 * t).exp() + (-t).exp());
        }
        let g = grow.dominant_mode().unwrap();
        assert!(g.real && (g.ratio - (0.075f64).exp()).abs() < 1e-9, "{g:?}");
        let m = transient.dominant_mode().unwrap();
        assert!(m.ratio < 1.0, "{m:?}");
        // Its changes did grow at first: a rule on two growing changes would have fired.
        let mut early = Trend::new(1);
        let mut grew = 0;
        for k in 0..5 {
            let t = k as f64 * 0.25;
            early.push(1.0 - 2.0 * (-0.5 * t).exp() + (-t).exp());
            let (d1, d2) = early.changes();
            if early.ready() && d1 * d2 > 0.0 && d2.abs() > d1.abs() {
                grew += 1;
            }
        }
        assert!(grew >= 2, "{grew}");
    }

    #[test]
    fn a_constant_drift_never_is() {
        let mut t = Trend::new(5);
        for k in 0..50 {
            t.push(1e-4 * k as f64);
        }
        assert!(t.remainder() > 1.0);
        assert!(!t.steady(1.0));
    }
}
