//! A setup from a model and the options of `gggv sweep`, by value: one place for the order
//! in which the CLI's flags apply, for every caller that takes the same options (the Python
//! package's `gggv.Setup(...)` keywords).

use super::{Range, Setup, OCD_FILE};
use crate::error::{Error, Result};
use crate::maneuver::Procedure;
use crate::model::{FrictionAxles, OcdParams};
use crate::registry;

/// The options of a sweep on top of a model's defaults; `None` (or empty) keeps the default.
/// [`Setup::from_options`] applies them in the order of `gggv sweep`'s flags.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// `--model`: a registry name, or the path of an OCD DOUBLE_TRACK parameter file (a name
    /// that ends in `.json` or contains `/`; see [`is_model_file`]).
    pub model: Option<String>,
    /// `--config`: the text of a TOML setup or a `gggv.json`, and its name for messages.
    pub config: Option<(String, String)>,
    /// `--procedure`.
    pub procedure: Option<Procedure>,
    /// `--dt` [s].
    pub dt_s: Option<f64>,
    /// `--cdiff`: share of drive torque on the rear axle.
    pub rear_drive_share: Option<f64>,
    /// `--brake-balance`: share of brake torque on the front axle.
    pub brake_front_share: Option<f64>,
    /// `--mu-axles`.
    pub mu_axles: Option<FrictionAxles>,
    /// `--set KEY=VALUE`, in order.
    pub sets: Vec<String>,
    /// `--v`.
    pub v: Option<Range>,
    /// `--gz`.
    pub gz: Option<Range>,
    /// `--ax`.
    pub ax: Option<Range>,
    /// `--mu`.
    pub mu: Option<Range>,
    /// `--ax-adaptive` [m/s²].
    pub ax_adaptive_tol_mps2: Option<f64>,
    /// `--no-insert-zero` is `Some(false)`.
    pub insert_zero_ax: Option<bool>,
}

impl Options {
    /// The options by name, in the order they are listed: the keywords of the Python
    /// package's `gggv.Setup(...)`. Each is `gggv sweep`'s flag with `_` written `-`, but
    /// `insert_zero_ax`, whose flag is `--no-insert-zero` (it only turns the zero off).
    /// `config` is not among them: Python reads a setup file with `Setup.load(path, ...)`.
    pub const NAMES: &'static [&'static str] = &[
        "model",
        "v",
        "gz",
        "ax",
        "mu",
        "dt",
        "ax_adaptive",
        "set",
        "procedure",
        "mu_axles",
        "cdiff",
        "brake_balance",
        "insert_zero_ax",
    ];
}

/// Whether a `--model` value names a parameter file rather than a registry model.
pub fn is_model_file(model: &str) -> bool {
    model.ends_with(".json") || model.contains('/')
}

impl Setup {
    /// The setup `gggv sweep` builds from the same options: the config file (or the
    /// defaults) for the model and procedure, a model file's parameters kept whole, then
    /// the drive split, dt, μ axles, the `--set` overrides, the grid axes, the adaptive
    /// tolerance and the a_x zero; checked with [`Setup::validate`]. Errors name the option
    /// (or the setup key) and what is allowed.
    pub fn from_options(o: &Options) -> Result<Setup> {
        let model_file = o.model.as_deref().filter(|m| is_model_file(m));
        if let Some(m) = o.model.as_deref().filter(|m| !is_model_file(m)) {
            registry::find(m)?;
        }
        let file_params = match model_file {
            Some(m) => {
                let text = std::fs::read_to_string(m).map_err(|e| Error::Config {
                    source_name: format!("model file {m}"),
                    message: e.to_string(),
                })?;
                Some(OcdParams::from_json_str(&text, m)?)
            }
            None => None,
        };
        let model_name = if file_params.is_some() {
            Some(OCD_FILE)
        } else {
            o.model.as_deref()
        };
        let (text, source) = match &o.config {
            Some((text, source)) => (text.as_str(), source.as_str()),
            None => ("{}", "the defaults"),
        };
        let mut setup = Setup::from_text(text, source, model_name, o.procedure)?;
        if let Some(p) = file_params {
            setup.ocd.set = p.to_json_map().into_iter().collect();
        }
        if let Some(x) = o.rear_drive_share {
            setup.drive.rear_drive_share = x;
        }
        if let Some(x) = o.brake_front_share {
            setup.drive.brake_front_share = x;
        }
        if let Some(dt) = o.dt_s {
            setup.maneuver.dt_s = dt;
        }
        if let Some(axles) = o.mu_axles {
            setup.grid.mu_axles = axles;
        }
        if !o.sets.is_empty() {
            setup = setup.with_overrides(&o.sets)?;
        }
        for (range, slot) in [
            (o.v, &mut setup.grid.v),
            (o.gz, &mut setup.grid.gz),
            (o.ax, &mut setup.grid.ax),
            (o.mu, &mut setup.grid.mu),
        ] {
            if let Some(range) = range {
                *slot = range;
            }
        }
        if let Some(tol) = o.ax_adaptive_tol_mps2 {
            setup.grid.ax_adaptive_tol_mps2 = tol;
        }
        if let Some(zero) = o.insert_zero_ax {
            setup.grid.insert_zero_ax = zero;
        }
        setup.validate()?;
        Ok(setup)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_options_is_the_models_default_sweep() {
        assert_eq!(
            Setup::from_options(&Options::default()).unwrap(),
            Setup::default()
        );
        let o = Options {
            model: Some("ocd-mf52".into()),
            ..Options::default()
        };
        assert_eq!(
            Setup::from_options(&o).unwrap(),
            Setup::for_model("ocd-mf52", Procedure::Gggv).unwrap()
        );
    }

    #[test]
    fn options_apply_as_the_cli_flags_do() {
        let o = Options {
            model: Some("ocd-mf52".into()),
            dt_s: Some(0.001),
            v: Some(Range::new(30.0, 40.0, 2)),
            ax_adaptive_tol_mps2: Some(0.5),
            insert_zero_ax: Some(false),
            sets: vec!["vehicle_dynamics_double_track.mass_vehicle_kg=850".into()],
            ..Options::default()
        };
        let s = Setup::from_options(&o).unwrap();
        let mut expected = Setup::for_model("ocd-mf52", Procedure::Gggv).unwrap();
        expected.maneuver.dt_s = 0.001;
        expected = expected
            .with_overrides(&["vehicle_dynamics_double_track.mass_vehicle_kg=850"])
            .unwrap();
        expected.grid.v = Range::new(30.0, 40.0, 2);
        expected.grid.ax_adaptive_tol_mps2 = 0.5;
        expected.grid.insert_zero_ax = false;
        assert_eq!(s, expected);
        // A config file is read first, the options win over it.
        let o = Options {
            config: Some(("[validation]\nmass_kg = 900.0\n".into(), "t.toml".into())),
            sets: vec!["validation.mass_kg=950".into()],
            ..Options::default()
        };
        assert_eq!(Setup::from_options(&o).unwrap().validation.mass_kg, 950.0);
    }

    #[test]
    fn bad_options_name_what_is_wrong() {
        for (o, says) in [
            (
                Options {
                    model: Some("nope".into()),
                    ..Options::default()
                },
                "invalid model = nope: allowed: validation, ocd-mf52",
            ),
            (
                Options {
                    v: Some(Range::new(0.5, 2.0, 2)),
                    ..Options::default()
                },
                "invalid grid.v = 0.5:2:2: speeds must be > 1 m/s",
            ),
            (
                Options {
                    model: Some("ocd-mf52".into()),
                    v: Some(Range::new(5.0, 9.0, 3)),
                    ..Options::default()
                },
                "invalid grid.v = 5:9:3: the double-track model fades its external forces below \
                 v_x = 7 m/s",
            ),
            (
                Options {
                    sets: vec!["validation.mass=1".into()],
                    ..Options::default()
                },
                "invalid --set = validation.mass=1: there is no setting 'validation.mass'",
            ),
            (
                Options {
                    model: Some("/nonexistent/car.json".into()),
                    ..Options::default()
                },
                "cannot read model file /nonexistent/car.json",
            ),
        ] {
            let e = Setup::from_options(&o).unwrap_err().to_string();
            assert!(e.starts_with(says), "{e}");
        }
        // Below 7.5 m/s the double-track model runs a_x = 0 only (the virtual force is 0).
        let o = Options {
            model: Some("ocd-mf52".into()),
            v: Some(Range::new(5.0, 9.0, 3)),
            ax: Some(Range::single(0.0)),
            ..Options::default()
        };
        assert!(Setup::from_options(&o).is_ok());
    }
}
