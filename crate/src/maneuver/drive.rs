//! The one loop that steps the model: a [`Driver`] (one phase, or the sequence of the run's
//! phases) answers every sample with a steering angle, "again" or "done"; [`drive`] reads the
//! plant, asks the driver and integrates the model over the control period. The main run and
//! every held-steering test of the stability search go through it.

use std::sync::atomic::AtomicBool;

use super::plant::{Observation, Plant, Recorder};
use super::{DriveSettings, ManeuverSettings, Phase, StopReason};
use crate::model::VehicleModel;

/// What a driver answers a sample with.
pub(super) enum Control<O> {
    /// Send this steering angle and go on.
    Steer(f64),
    /// The driver changed the plant (restored a saved state): read it again before acting.
    Again,
    /// The driver is done.
    Done(O),
}

/// The context every phase reads.
#[derive(Clone, Copy)]
pub(super) struct Ctx<'a> {
    pub s: &'a ManeuverSettings,
    pub drive: &'a DriveSettings,
    /// The target's a_x [m/s²] (for a_y,corr).
    pub ax_target: f64,
    /// The ramp's rate δ̇ [rad/s] (0 before the ramp): how slowly a hold steers on from a
    /// steady state.
    pub ramp_rate: f64,
    pub cancel: Option<&'a AtomicBool>,
}

/// A phase, or a sequence of phases, driving the plant sample by sample.
pub(super) trait Driver<M> {
    /// What the driver ends with.
    type Output;
    /// The phase the sample just answered is recorded under.
    fn phase(&self) -> Phase;
    /// Answers one sample; may change the plant (e.g. freeze its torque).
    fn sample(&mut self, o: &Observation, plant: &mut Plant<M>) -> Control<Self::Output>;
    /// The plant could not be read: its outputs are not finite, the model diverged, or the
    /// run was cancelled (`reason`). `last` is the last sample that could be read.
    fn interrupted(&mut self, reason: StopReason, last: &Observation) -> Self::Output;
}

/// Drives `plant` with `driver` until it is done.
pub(super) fn drive<M: VehicleModel, D: Driver<M>>(
    plant: &mut Plant<M>,
    driver: &mut D,
    cx: &Ctx<'_>,
    mut record: Option<&mut Recorder<'_>>,
) -> D::Output {
    let mut o = Observation::nan(plant.steps);
    let mut last = o;
    loop {
        if let Err(reason) = plant.observe(cx.s, cx.cancel, &mut o) {
            return driver.interrupted(reason, &last);
        }
        last = o;
        match driver.sample(&o, plant) {
            Control::Steer(delta) => {
                let phase = driver.phase();
                plant.actuate(&o, delta, phase, cx.s, cx.drive, record.as_deref_mut());
            }
            Control::Again => {}
            Control::Done(out) => return out,
        }
    }
}
