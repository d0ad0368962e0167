//! A run in words: why it stopped, where it ran, what it found and how the stability search
//! got there. The one text the CLI (`gggv run`), the page (hover and single-run inspector)
//! and the Python package show.

use super::{LimitMethod, Phase, RunResult, StopDetail, StopReason, Target, Verdict};

/// Whether a text names the μ of a run: in a sweep of several μ (`grid_mus`), or of one μ
/// other than 1. The one rule of the hover, the inspector's title, the κ and 3-D charts' μ
/// and the download names.
pub fn shows_mu(grid_mus: &[f64], mu: f64) -> bool {
    grid_mus.len() > 1 || mu != 1.0
}

/// A number as Rust (and the CLI) writes it: the shortest text that reads back as the same
/// number, never "-0".
pub fn number(x: f64) -> String {
    format!("{}", x + 0.0)
}

/// A number with `digits` decimals (never "-0.000").
pub fn fixed(x: f64, digits: usize) -> String {
    format!("{:.*}", digits, x + 0.0)
}

/// "v = 30 m/s, g̃ = 9.81 m/s², μ = 0.8, a_x = `ax` m/s²" (μ only where [`shows_mu`]).
pub fn target_words(t: &Target, grid_mus: &[f64], ax: &str) -> String {
    let mu = if shows_mu(grid_mus, t.mu) {
        format!(", μ = {}", number(t.mu))
    } else {
        String::new()
    };
    format!(
        "v = {} m/s, g̃ = {} m/s²{mu}, a_x = {ax} m/s²",
        number(t.v_mps),
        number(t.gz_mps2)
    )
}

/// ", a_y,max = 19.8997 m/s², κ = 151.37 m/s²/rad" for the values a run has.
pub fn limit_values(ay_corr: Option<f64>, kappa: Option<f64>) -> String {
    let mut s = String::new();
    if let Some(ay) = ay_corr.filter(|x| x.is_finite()) {
        s += &format!(", a_y,max = {} m/s²", fixed(ay, 4));
    }
    if let Some(k) = kappa.filter(|x| x.is_finite()) {
        s += &format!(", κ = {} m/s²/rad", fixed(k, 2));
    }
    s
}

/// Where a limit value comes from, in words.
pub fn limit_method_words(method: LimitMethod) -> &'static str {
    match method {
        LimitMethod::RampPeak => {
            "the ramp's a_y peak (a clean understeer peak: the car was steady there, every wheel rolling)"
        }
        LimitMethod::RampLastStable => "the ramp's last stable sample before the instability",
        LimitMethod::RampReference => "the reference's scoring of the ramp",
        LimitMethod::StabilitySearch => "the stability search (held-steering tests)",
    }
}

/// The columns of [`RunResult::hold_cells`].
pub const HOLD_COLUMNS: [&str; 6] = [
    "#",
    "held δ [rad]",
    "verdict",
    "a_y,corr [m/s²]",
    "β [rad]",
    "held [s]",
];

impl Phase {
    /// The phase explained for teaching, as the single-run inspector shows it: (title, text).
    /// For [`Phase::Hold`], why the ramp alone is not enough and what the held-steering tests
    /// of the stability search do.
    pub fn explanation(self) -> (&'static str, &'static str) {
        match self {
            Phase::Settle => (
                "Settle",
                "The external forces F_x,ext = −m·a_x and F_z,ext = −m·(g̃ − 9.81) ramp in while \
                 the speed PID holds v. The tires now carry the loads of the target accelerations, \
                 but the car does not speed up or slow down. Should braked wheels lock or driven \
                 wheels spin, the target is beyond the tires' braking or traction limit and the \
                 run stops.",
            ),
            Phase::SettleCheck => (
                "Settle check",
                "The car did not settle in time. The speed PID's torque is held fixed for a while \
                 to tell the car from the driver: if the car keeps oscillating with its inputs \
                 fixed, it cannot hold this a_x at this speed (a braking or traction limit); if \
                 the oscillation dies out, the controller drove it, and the settle starts again \
                 with gentler gains.",
            ),
            Phase::StepTest => (
                "Gain test",
                "On the settled car a small steering step Δδ is applied and held (by gggv's \
                 procedure until the lateral response is steady). The lateral acceleration it \
                 produces gives the gain κ = Δa_y/Δδ, which sets the ramp rate δ̇ = (target rate \
                 of a_y)/κ, 1 m/s³ by default: slow enough to stay quasi-steady.",
            ),
            Phase::StepReturn => (
                "Return (reference)",
                "The reference procedure steers back to straight and waits for a_y to decay before \
                 ramping.",
            ),
            Phase::WaitRamp => (
                "Wait",
                "κ is known; the ramp starts on the next settled, calm sample.",
            ),
            Phase::Ramp => (
                "Ramp",
                "The steering rises at δ̇, so a_y rises at about the target rate. The ramp ends at \
                 the understeer peak (a_y has stopped rising), at open-loop instability (the yaw \
                 rate departs from a_y·cosβ/v, or that error grows fast) or at the steering limit. \
                 States are saved on the way for the stability search.",
            ),
            Phase::Stopped => (
                "Stop",
                "The run ends. At a clean understeer peak (the car steady there, no wheel locked \
                 or spun on the ramp) the ramp's a_y peak is the limit, corrected for side \
                 slip. Any other end of the ramp (an instability, the steering limit, a peak the \
                 car was not steady at) is decided by the held-steering tests of the stability \
                 search below; the reference procedure, which has none, scores the ramp itself. \
                 A run stopped before the ramp has no limit.",
            ),
            Phase::Hold => (
                "Held-steering tests",
                "Why the ramp alone is not enough: where the limit is oversteer, the steady states \
                 end in a fold. Just above the largest stable steering angle the car does not spin \
                 at once; it drifts for tens of seconds with a_y still climbing and small \
                 yaw-error signals, so any ramp, at any rate, runs past the fold and counts the \
                 a_y of a beginning spin. The stability search therefore holds the steering fixed \
                 at chosen angles, each reached slowly from a state on the branch (the end of the \
                 steady hold just below, or a state saved during the ramp), and watches whether \
                 a_y·cosβ, β and the yaw rate settle (steady) or run away (leaving). The limit is \
                 the largest a_y the car holds: the fold of the steady holds just below the \
                 smallest angle the car left, the top of the cubic δ(a_y) through four of them \
                 (with three, the fit a_f − c·√(δ_f − δ)), where it lies close above the best \
                 steady hold; otherwise that hold itself.",
            ),
        }
    }
}

impl Verdict {
    /// serde's name of a verdict: steady, leaving, undecided.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Steady => "steady",
            Verdict::Leaving => "leaving",
            Verdict::Undecided => "undecided",
        }
    }
}

impl RunResult {
    /// Why the run stopped, in a sentence ([`stop_sentence`]).
    pub fn stop_sentence(&self) -> String {
        stop_sentence(self.stop_reason, self.stop.as_ref())
    }

    /// "v = 30 m/s, g̃ = 9.81 m/s², a_x = 0 m/s² → understeer, a_y,max = 19.8997 m/s², κ =
    /// 151.37 m/s²/rad": the single-run title (μ as [`shows_mu`] says for `grid_mus`).
    pub fn title(&self, grid_mus: &[f64]) -> String {
        format!(
            "{} → {}{}",
            target_words(&self.target, grid_mus, &number(self.target.ax_mps2)),
            self.status.as_str(),
            limit_values(self.ay_corr_mps2, self.kappa_mps2_per_rad)
        )
    }

    /// What the stability search found against the ramp alone: "the ramp alone gave a_y,corr
    /// = 7.5512 m/s² at δ = 0.017000 rad; the held-steering tests give 7.0712 m/s² at δ =
    /// 0.016760 rad (the fitted fold)"; `None` for a run without a search.
    pub fn hold_summary(&self) -> Option<String> {
        let l = self
            .limit
            .as_ref()
            .filter(|l| l.method == LimitMethod::StabilitySearch)?;
        let found = match self.ay_corr_mps2 {
            Some(ay) => format!("{} m/s² at δ = {} rad", fixed(ay, 4), fixed(l.delta_rad, 6)),
            None => "no steady state".to_string(),
        };
        Some(format!(
            "the ramp alone gave a_y,corr = {} m/s² at δ = {} rad; the held-steering tests give {found}{}",
            fixed(l.ramp_ay_corr_mps2, 4),
            fixed(l.ramp_delta_rad, 6),
            if l.fold.is_some() { " (the fitted fold)" } else { "" }
        ))
    }

    /// The held-steering tests of the stability search as text cells ([`HOLD_COLUMNS`]), with
    /// the precisions `gggv run` and the inspector show; none for a run without a search.
    pub fn hold_cells(&self) -> Vec<[String; 6]> {
        let holds = self.limit.as_ref().map_or(&[][..], |l| &l.holds[..]);
        holds
            .iter()
            .enumerate()
            .map(|(k, h)| {
                [
                    (k + 1).to_string(),
                    fixed(h.delta_rad, 7),
                    h.verdict.as_str().to_string(),
                    fixed(h.ay_corr_mps2, 4),
                    fixed(h.beta_rad, 5),
                    fixed(h.held_s, 1),
                ]
            })
            .collect()
    }
}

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
             of a hundred-thousandth of a radian makes the car run away from straight running{at}"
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

    #[test]
    fn verdicts_read_as_their_json_names_and_numbers_as_rust_writes_them() {
        for v in [Verdict::Steady, Verdict::Leaving, Verdict::Undecided] {
            assert_eq!(serde_json::to_value(v).unwrap(), v.as_str());
        }
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(9.81), "9.81");
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert!(!shows_mu(&[1.0], 1.0));
        assert!(shows_mu(&[0.8], 0.8));
        assert!(shows_mu(&[0.8, 1.0], 1.0));
    }
}
