//! Why a run stopped, in a sentence: the one text the CLI (`gggv run`), the page (hover and
//! single-run inspector) and the Python package show.

use super::{RunResult, StopDetail, StopReason};

/// The wheels of a stop as the subject of a sentence, and whether it is plural: "the front
/// wheels", "the rear-left wheel", "all four wheels".
fn wheels(names: &[String]) -> (String, bool) {
    let text = wheel_words(names);
    let plural = names.len() != 1;
    if text.starts_with("all ") {
        (text, plural)
    } else {
        (format!("the {text}"), plural)
    }
}

/// The wheels in words: "front wheels", "rear-left wheel", "all four wheels".
fn wheel_words(names: &[String]) -> String {
    let has = |n: &str| names.iter().any(|w| w == n);
    let front = has("FL") && has("FR");
    let rear = has("RL") && has("RR");
    fn one(n: &str) -> &str {
        match n {
            "FL" => "front-left",
            "FR" => "front-right",
            "RL" => "rear-left",
            "RR" => "rear-right",
            other => other,
        }
    }
    match (front, rear) {
        (true, true) => "all four wheels".to_string(),
        (true, false) if names.len() == 2 => "front wheels".to_string(),
        (false, true) if names.len() == 2 => "rear wheels".to_string(),
        _ => {
            let list: Vec<&str> = names.iter().map(|n| one(n)).collect();
            match list.len() {
                0 => "wheels".to_string(),
                1 => format!("{} wheel", list[0]),
                _ => format!("{} wheels", list.join(" and ")),
            }
        }
    }
}

impl RunResult {
    /// Why the run stopped, in a sentence ([`stop_sentence`]).
    pub fn stop_sentence(&self) -> String {
        stop_sentence(self.stop_reason, self.stop.as_ref())
    }
}

/// Why a run stopped for `reason` (with the time and wheels of `stop`, where known), in a
/// sentence without a trailing period, e.g. "beyond the braking limit: the front wheels lock
/// at 1.2 s".
pub fn stop_sentence(reason: StopReason, stop: Option<&StopDetail>) -> String {
    let at = stop
        .map(|d| format!(" at {:.1} s", d.t_s))
        .unwrap_or_default();
    let named = stop.filter(|d| !d.wheels.is_empty());
    match reason {
        StopReason::BrakeLimit => match named {
            Some(d) => {
                let (who, plural) = wheels(&d.wheels);
                let verb = if plural { "lock" } else { "locks" };
                format!("beyond the braking limit: {who} {verb}{at}")
            }
            None => format!(
                "beyond the braking limit: with the brake torque held fixed (from{at}) the car \
                 keeps oscillating instead of settling; it cannot hold this deceleration"
            ),
        },
        StopReason::TractionLimit => match named {
            Some(d) => {
                let (who, plural) = wheels(&d.wheels);
                let verb = if plural { "spin" } else { "spins" };
                format!("beyond the traction limit: {who} {verb}{at}")
            }
            None => format!(
                "beyond the traction limit: with the drive torque held fixed (from{at}) the car \
                 keeps oscillating, its driven wheels spinning up and gripping in turn; it cannot \
                 hold this acceleration"
            ),
        },
        StopReason::SpeedLost => format!(
            "the car cannot hold its speed: it was more than 5 m/s off the target{at} (its \
             force limit at this a_x)"
        ),
        StopReason::StraightUnstable => format!(
            "not open-loop stable near straight running under this load: even a steering step \
             of a ten-thousandth of a radian spins the car{at}"
        ),
        StopReason::DriverOscillation => format!(
            "our driver, not the car: the speed controller kept the car oscillating (checked{at}), \
             with the torque held fixed the oscillation dies out"
        ),
        StopReason::PeakFound => {
            "the ramp found the understeer peak: a_y stopped rising with the car steady".to_string()
        }
        StopReason::Instability => {
            "open-loop instability: the yaw error or its rate passed its threshold during the ramp"
                .to_string()
        }
        StopReason::SteeringLimit => "the steering reached its limit before a_y peaked".to_string(),
        StopReason::TimeLimit => {
            "our driver, not the car: the run reached its time limit".to_string()
        }
        StopReason::KappaNotPositive => {
            "the gain test measured a lateral-acceleration gain κ ≤ 0".to_string()
        }
        StopReason::KappaNotSteady => {
            "the response to the gain-test step never became steady".to_string()
        }
        StopReason::NonFinite => {
            "the simulation diverged: the model's outputs became non-finite".to_string()
        }
        StopReason::Diverged => "the simulation diverged: accelerations passed 10 g".to_string(),
        StopReason::NoStableSample => "the ramp was unstable from its first sample".to_string(),
        StopReason::Cancelled => "cancelled".to_string(),
        StopReason::NoSteadyState => {
            "the car holds straight running but no turn: no held steering angle was steady"
                .to_string()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn detail(wheels: &[&str]) -> StopDetail {
        StopDetail {
            t_s: 1.25,
            wheels: wheels.iter().map(|w| w.to_string()).collect(),
        }
    }

    #[test]
    fn sentences_name_the_wheels_and_the_time() {
        let s = |r, w: &[&str]| stop_sentence(r, Some(&detail(w)));
        assert_eq!(
            s(StopReason::BrakeLimit, &["FL", "FR"]),
            "beyond the braking limit: the front wheels lock at 1.2 s"
        );
        assert_eq!(
            s(StopReason::BrakeLimit, &["FL"]),
            "beyond the braking limit: the front-left wheel locks at 1.2 s"
        );
        assert_eq!(
            s(StopReason::BrakeLimit, &["FL", "FR", "RL", "RR"]),
            "beyond the braking limit: all four wheels lock at 1.2 s"
        );
        assert_eq!(
            s(StopReason::TractionLimit, &["RL", "RR"]),
            "beyond the traction limit: the rear wheels spin at 1.2 s"
        );
        assert_eq!(
            s(StopReason::TractionLimit, &["RR", "FR"]),
            "beyond the traction limit: the rear-right and front-right wheels spin at 1.2 s"
        );
        assert!(stop_sentence(StopReason::TractionLimit, None).contains("oscillating"));
    }
}
