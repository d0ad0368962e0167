//! The speed controller: a PID on v with output clamping and anti-windup.

/// PID on the speed error e = v_set − v, giving the total wheel torque [N·m].
///
/// Anti-windup by conditional integration: the integral only grows while the output is not
/// saturated, or while the error drives it back out of saturation (the reference's PID winds
/// up, `qss-procedure.md` §5).
#[derive(Clone, Copy, Debug)]
pub struct SpeedPid {
    kp: f64,
    ki: f64,
    kd: f64,
    out_min: f64,
    out_max: f64,
    integral: f64,
    last_error: Option<f64>,
    anti_windup: bool,
}

impl SpeedPid {
    /// A controller with gains (kp, ki, kd) and output limits [min, max].
    pub fn new(kp: f64, ki: f64, kd: f64, out_min: f64, out_max: f64) -> Self {
        Self {
            kp,
            ki,
            kd,
            out_min,
            out_max,
            integral: 0.0,
            last_error: None,
            anti_windup: true,
        }
    }

    /// With `false`, the integral keeps accumulating while the output is clamped (the
    /// reference's controller, `qss-procedure.md` §2).
    pub fn with_anti_windup(self, anti_windup: bool) -> Self {
        Self {
            anti_windup,
            ..self
        }
    }

    /// The same controller with every gain times `factor` (its integral kept).
    pub fn scaled(self, factor: f64) -> Self {
        Self {
            kp: self.kp * factor,
            ki: self.ki * factor,
            kd: self.kd * factor,
            ..self
        }
    }

    /// One controller update with error `e` over `dt_s` and a feedforward `bias` added to
    /// the output; returns the clamped output.
    #[inline]
    pub fn update(&mut self, e: f64, dt_s: f64, bias: f64) -> f64 {
        let derivative = self.last_error.map_or(0.0, |last| (e - last) / dt_s);
        self.last_error = Some(e);
        let integral = self.integral + e * dt_s;
        let raw = bias + self.kp * e + self.ki * integral + self.kd * derivative;
        let saturated_high = raw > self.out_max && e > 0.0;
        let saturated_low = raw < self.out_min && e < 0.0;
        if !self.anti_windup || !(saturated_high || saturated_low) {
            self.integral = integral;
        }
        let u = bias + self.kp * e + self.ki * self.integral + self.kd * derivative;
        u.clamp(self.out_min, self.out_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn proportional_and_integral_terms() {
        let mut pid = SpeedPid::new(1000.0, 800.0, 0.0, -15000.0, 10000.0);
        assert_relative_eq!(pid.update(0.5, 0.004, 0.0), 1000.0 * 0.5 + 800.0 * 0.002);
        assert_relative_eq!(pid.update(0.5, 0.004, 0.0), 1000.0 * 0.5 + 800.0 * 0.004);
    }

    #[test]
    fn integral_does_not_wind_up_while_saturated() {
        let mut pid = SpeedPid::new(1000.0, 800.0, 0.0, -15000.0, 10000.0);
        for _ in 0..10_000 {
            assert_eq!(pid.update(20.0, 0.004, 0.0), 10000.0);
        }
        // Without anti-windup the integral would be 800 m; a reversed error must act at once.
        assert!(pid.update(-1.0, 0.004, 0.0) < 0.0);
    }
}
