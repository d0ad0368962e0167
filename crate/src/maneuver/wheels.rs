//! Wheels that lock or spin: one rule for a run's phases, the stability search's holds and
//! the held-steering check (`gggv verify`). A wheel whose slip ω r / v_x − 1 stays beyond
//! ±[`WHEEL_SLIP_LIMIT`] for [`WHEEL_HOLD_S`] is locked (braking) or spinning (drive): the
//! car is beyond its braking or traction limit, or, in a turn, has left the turn it held (the
//! state it slides into can be as still as a steady turn).

use super::plant::Observation;
use super::StopReason;

/// A wheel whose slip stays beyond ± this [`WHEEL_HOLD_S`] long slides: far past the force
/// peak of any tire (at 0.05–0.25).
pub const WHEEL_SLIP_LIMIT: f64 = 0.5;
/// See [`WHEEL_SLIP_LIMIT`] [s].
pub const WHEEL_HOLD_S: f64 = 0.2;

/// Which wheels slide at this sample: slip beyond ±[`WHEEL_SLIP_LIMIT`].
#[inline(always)]
pub(super) fn sliding(o: &Observation) -> [bool; 4] {
    o.slip.map(|k| k.abs() > WHEEL_SLIP_LIMIT)
}

/// Watches the wheels' slip sample by sample.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct WheelWatch {
    since: Option<u64>,
    wheels: [bool; 4],
}

impl WheelWatch {
    /// Watches one sample; `Some` when a wheel has been locked or spinning for `hold`
    /// samples: the reason, the first such sample and the wheels that slid.
    pub fn watch(&mut self, o: &Observation, hold: u64) -> Option<(StopReason, u64, [bool; 4])> {
        let sliding = sliding(o);
        if !o.active || !sliding.iter().any(|&w| w) {
            self.since = None;
            return None;
        }
        let since = *self.since.get_or_insert(o.i);
        for (w, s) in self.wheels.iter_mut().zip(sliding) {
            *w |= s;
        }
        if o.i - since < hold {
            return None;
        }
        let locked = (0..4).any(|i| self.wheels[i] && o.slip[i] < 0.0);
        let reason = if locked {
            StopReason::BrakeLimit
        } else {
            StopReason::TractionLimit
        };
        Some((reason, since, self.wheels))
    }
}
