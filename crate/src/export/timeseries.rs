//! A run's time series as files, as `gggv run` writes them: `timeseries.csv` (the run) and
//! `holds.csv` (its held-steering tests).

use super::columns::SampleColumn;
use crate::maneuver::TimeSeries;

/// `timeseries.csv`: a header, then one row per sample: the [`SampleColumn`]s, then the
/// model's signals (`ts.signal_names`). Numbers use Rust's shortest round-trip form, the phase
/// its name.
pub fn timeseries_csv(ts: &TimeSeries) -> String {
    let mut s = String::with_capacity(256 * (ts.samples.len() + 1));
    push_header(&mut s, ts, false);
    push_rows(&mut s, ts, None);
    s
}

/// `holds.csv`: the held-steering tests' series (`ts.holds`) one after the other under one
/// header, as [`timeseries_csv`] with a first column `hold` (1, 2, … in the order of the
/// tests); `None` for a run without held-steering tests.
pub fn holds_csv(ts: &TimeSeries) -> Option<String> {
    let first = ts.holds.first()?;
    let rows: usize = ts.holds.iter().map(|h| h.samples.len()).sum();
    let mut s = String::with_capacity(256 * (rows + 1));
    push_header(&mut s, first, true);
    for (k, hold) in ts.holds.iter().enumerate() {
        push_rows(&mut s, hold, Some(k + 1));
    }
    Some(s)
}

/// The header line: `hold` first if `with_hold`, the columns' names, the signals' names.
fn push_header(s: &mut String, ts: &TimeSeries, with_hold: bool) {
    if with_hold {
        s.push_str("hold,");
    }
    for (i, c) in SampleColumn::ALL.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(c.spec().name);
    }
    for n in &ts.signal_names {
        s.push(',');
        s.push_str(n);
    }
    s.push('\n');
}

/// One line per sample of `ts`, led by the hold's number if it is one.
fn push_rows(s: &mut String, ts: &TimeSeries, hold: Option<usize>) {
    use std::fmt::Write as _;
    let specs: Vec<_> = SampleColumn::ALL.iter().map(|c| c.spec()).collect();
    let width = ts.signal_names.len();
    for (i, x) in ts.samples.iter().enumerate() {
        if let Some(k) = hold {
            let _ = write!(s, "{k},");
        }
        for (j, spec) in specs.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            spec.get.write_text(x, s);
        }
        for v in &ts.signals[i * width..(i + 1) * width] {
            let _ = write!(s, ",{v}");
        }
        s.push('\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maneuver::Target;
    use crate::setup::Setup;

    /// The header of both files, pinned: it is what readers of `gggv run`'s files rely on.
    #[test]
    fn the_files_keep_their_columns() {
        let setup = Setup::from_text(r#"{"model": "ocd-mf52"}"#, "test", None, None).unwrap();
        let target = Target {
            gz_mps2: 9.81,
            mu: 1.0,
            v_mps: 30.0,
            ax_mps2: -9.0,
        };
        let (_, ts) = crate::sweep::run_single(&setup, &target).unwrap();
        let columns = "t_s,phase,delta_rad,v_mps,ax_mps2,ay_mps2,yaw_rate_radps,beta_rad,\
                       torque_nm,ext_force_x_n,ext_force_z_n,yaw_err_radps,yaw_err_rate_radps2";
        let signals = ts.signal_names.join(",");
        assert!(!signals.is_empty());
        let csv = timeseries_csv(&ts);
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some(format!("{columns},{signals}").as_str()));
        assert_eq!(lines.count(), ts.samples.len());
        let first = &ts.samples[0];
        let row = csv.lines().nth(1).unwrap();
        assert!(
            row.starts_with(&format!(
                "{},{},{},",
                first.t_s,
                first.phase.as_str(),
                first.delta_rad
            )),
            "{row}"
        );
        let holds = holds_csv(&ts).expect("MF52 at v = 30, a_x = -9 holds its steering");
        let mut lines = holds.lines();
        assert_eq!(
            lines.next(),
            Some(format!("hold,{columns},{signals}").as_str())
        );
        let n: usize = ts.holds.iter().map(|h| h.samples.len()).sum();
        assert_eq!(lines.clone().count(), n);
        assert!(lines.next().unwrap().starts_with("1,"));
        assert!(holds
            .lines()
            .last()
            .unwrap()
            .starts_with(&format!("{},", ts.holds.len())));
    }
}
