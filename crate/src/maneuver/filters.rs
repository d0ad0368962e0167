//! O(1) moving means over the last N samples, the current sample excluded.

/// Mean of the last `N` pushed values. Keeps a running sum that is recomputed from the ring
/// buffer once per wrap, so rounding error cannot accumulate over a long run.
#[derive(Clone, Debug)]
pub struct MovingMean {
    buf: Vec<f64>,
    next: usize,
    filled: usize,
    sum: f64,
    inv_len: f64,
}

impl MovingMean {
    /// A window of `len` samples (at least 1).
    pub fn new(len: usize) -> Self {
        Self {
            buf: vec![0.0; len.max(1)],
            next: 0,
            filled: 0,
            sum: 0.0,
            inv_len: 1.0 / len.max(1) as f64,
        }
    }

    /// Whether `len` samples have been pushed.
    #[inline]
    pub fn is_full(&self) -> bool {
        self.filled == self.buf.len()
    }

    /// Pushes `x` and returns the value it replaced (0 while filling).
    #[inline]
    pub fn push(&mut self, x: f64) -> f64 {
        let old = self.buf[self.next];
        self.buf[self.next] = x;
        self.next += 1;
        if self.filled < self.buf.len() {
            self.filled += 1;
        }
        if self.next == self.buf.len() {
            self.next = 0;
            self.sum = self.buf.iter().sum();
        } else {
            self.sum += x - old;
        }
        old
    }

    /// The mean of the window (0 until it is full, as in the reference).
    #[inline]
    pub fn mean(&self) -> f64 {
        if self.is_full() {
            self.sum * self.inv_len
        } else {
            0.0
        }
    }
}

/// A delay line: the sample pushed `len` pushes ago (0 until then). What the window rates
/// need, without the running sum of [`MovingMean`].
#[derive(Clone, Debug)]
pub struct Delay {
    buf: Vec<f64>,
    next: usize,
}

impl Delay {
    /// A delay of `len` samples (at least 1).
    pub fn new(len: usize) -> Self {
        Self {
            buf: vec![0.0; len.max(1)],
            next: 0,
        }
    }

    /// Pushes `x` and returns the sample `len` pushes ago (0 while fewer were pushed).
    #[inline]
    pub fn push(&mut self, x: f64) -> f64 {
        let old = std::mem::replace(&mut self.buf[self.next], x);
        self.next += 1;
        if self.next == self.buf.len() {
            self.next = 0;
        }
        old
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_returns_the_sample_len_pushes_ago() {
        let mut d = Delay::new(3);
        assert_eq!([d.push(1.0), d.push(2.0), d.push(3.0)], [0.0; 3]);
        assert_eq!([d.push(4.0), d.push(5.0)], [1.0, 2.0]);
    }

    #[test]
    fn mean_of_the_last_n() {
        let mut m = MovingMean::new(3);
        for x in [1.0, 2.0] {
            m.push(x);
            assert_eq!(m.mean(), 0.0);
        }
        m.push(3.0);
        assert_eq!(m.mean(), 2.0);
        assert_eq!(m.push(10.0), 1.0);
        assert_eq!(m.mean(), 5.0);
    }
}
