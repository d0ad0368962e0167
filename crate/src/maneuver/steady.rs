//! Is a signal steady? Block means and their differences.
//!
//! A rate alone cannot tell: at the turning point of a diverging trajectory the rate is zero.
//! [`Trend`] keeps the means of the last three blocks of a signal, so two successive changes
//! d₁, d₂ are known. A converging signal has changes that shrink (|d₂| < |d₁|) and what is
//! left of its motion is about d₂·ρ/(1 − ρ) with ρ = d₂/d₁ (Aitken's Δ²); a signal in the
//! bottleneck above a fold, or running away, has changes that stop shrinking or grow.

/// Means of the last three blocks of `block` samples of one signal.
#[derive(Clone, Copy, Debug)]
pub(super) struct Trend {
    block: u64,
    inv_block: f64,
    n: u64,
    sum: f64,
    means: [f64; 3],
    blocks: u64,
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
        }
    }

    /// Adds a sample; `true` when it completed a block.
    #[inline]
    pub fn push(&mut self, x: f64) -> bool {
        self.sum += x;
        self.n += 1;
        if self.n < self.block {
            return false;
        }
        self.means = [self.means[1], self.means[2], self.sum * self.inv_block];
        self.sum = 0.0;
        self.n = 0;
        self.blocks += 1;
        true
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

    /// Running away: the last change is larger than `tol` and larger than the one before,
    /// in the same direction.
    pub fn accelerating(&self, tol: f64) -> bool {
        let (d1, d2) = self.changes();
        self.ready() && d2.abs() > tol && d1 * d2 > 0.0 && d2.abs() > d1.abs()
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
        assert!(t.accelerating(0.01));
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
