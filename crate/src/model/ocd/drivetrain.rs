//! Drivetrain WHEEL_TORQUE (spec §3): four wheel-spin states driven by one torque each.

use super::math::max;
use super::params::schema::ocd_params;

ocd_params! {
    /// Parameters of the WHEEL_TORQUE drivetrain (spec §3, §7.1; prefix `drivetrain.`).
    pub struct DrivetrainParams {
        /// Engine inertia [kg m²]; declared upstream but unused by WHEEL_TORQUE.
        i_engine_kgm2: f64 = "I_engine_kgm2", NonNegative;
        /// Spin inertia of one front wheel I_f [kg m²].
        i_wheel_front_kgm2: f64 = "I_wheel_front_kgm2", Positive;
        /// Spin inertia of one rear wheel I_r [kg m²]; also sets the low-speed extra inertia.
        i_wheel_rear_kgm2: f64 = "I_wheel_rear_kgm2", Positive;
    }
}

/// The WHEEL_TORQUE drivetrain with its parameters resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelTorqueDrivetrain {
    /// I_ax per wheel (FL, FR, RL, RR) [kg m²].
    inertia_kgm2: [f64; 4],
    /// 15·I_r [kg m²]: the low-speed extra inertia at ω̄ = 0.
    low_speed_kgm2: f64,
}

impl WheelTorqueDrivetrain {
    /// Resolves the parameters (already validated).
    pub fn new(p: &DrivetrainParams) -> Self {
        let (f, r) = (p.i_wheel_front_kgm2, p.i_wheel_rear_kgm2);
        Self {
            inertia_kgm2: [f, f, r, r],
            low_speed_kgm2: 15.0 * r,
        }
    }

    /// The spin inertia of each wheel at wheel speeds ω, the low-speed extra included [kg m²].
    pub fn effective_inertia_kgm2(&self, omega: &[f64; 4]) -> [f64; 4] {
        let mean = 0.25 * (omega[0] + omega[1] + omega[2] + omega[3]);
        let i_low = max(0.0, self.low_speed_kgm2 * (1.0 - mean / 20.0));
        self.inertia_kgm2.map(|i| i + i_low)
    }

    /// ω̇ per wheel from the current ω, the input torques and the load torques (spec §3).
    #[inline(always)]
    pub fn derivative(&self, omega: &[f64; 4], t_in: &[f64; 4], t_load: &[f64; 4]) -> [f64; 4] {
        let mean = 0.25 * (omega[0] + omega[1] + omega[2] + omega[3]);
        let i_low = max(0.0, self.low_speed_kgm2 * (1.0 - mean / 20.0));
        let mut d = [0.0; 4];
        for i in 0..4 {
            let w = (t_in[i] - t_load[i]) / (self.inertia_kgm2[i] + i_low);
            d[i] = if omega[i] < 1e-5 { max(0.0, w) } else { w };
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_speed_inertia_and_standstill_clamp() {
        let d = WheelTorqueDrivetrain::new(&DrivetrainParams {
            i_engine_kgm2: 2.0,
            i_wheel_front_kgm2: 1.15,
            i_wheel_rear_kgm2: 1.35,
        });
        // At rest the extra inertia is 15·1.35 on every wheel; negative ω̇ is blocked.
        let w = d.derivative(&[0.0; 4], &[100.0, -100.0, 100.0, 0.0], &[0.0; 4]);
        assert_eq!(w[0], 100.0 / (1.15 + 20.25));
        assert_eq!(w[1], 0.0);
        assert_eq!(w[2], 100.0 / (1.35 + 20.25));
        // Above ω̄ = 20 rad/s there is no extra inertia.
        let w = d.derivative(&[30.0; 4], &[0.0; 4], &[-1.35; 4]);
        assert_eq!(w[3], 1.0);
    }
}
