//! Sweep-level properties: determinism across thread counts, grid order, cancellation.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use gggv::export;
use gggv::setup::{Range, Setup};
use gggv::sweep::{self, Hooks};
use gggv::Error;

fn small_setup() -> Setup {
    let mut s = Setup::default();
    s.grid.ax = Range::new(-25.0, 19.0, 12);
    s
}

#[test]
fn csv_is_identical_for_any_thread_count() {
    let setup = small_setup();
    let csv = |threads| {
        let hooks = Hooks {
            threads: Some(threads),
            ..Hooks::default()
        };
        export::to_csv(&sweep::run_setup(&setup, &hooks).unwrap())
    };
    let one = csv(1);
    assert_eq!(one, csv(2));
    assert_eq!(one, csv(3));
}

#[test]
fn runs_are_in_grid_order_gz_slowest_ax_fastest() {
    let setup = small_setup();
    let r = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    let g = &r.grid;
    assert_eq!(r.runs.len(), g.gz.len() * g.v.len() * g.ax.len());
    for (i, run) in r.runs.iter().enumerate() {
        assert_eq!(run.target, g.target(i));
    }
    assert_eq!(r.runs[1].target.ax_mps2, g.ax[1]);
    assert_eq!(r.runs[g.ax.len()].target.v_mps, g.v[1]);
    assert_eq!(r.runs[g.ax.len() * g.v.len()].target.gz_mps2, g.gz[1]);
}

#[test]
fn progress_counts_every_run_and_cancel_stops() {
    let setup = small_setup();
    let calls = AtomicUsize::new(0);
    let progress = |_: usize, _: usize| {
        calls.fetch_add(1, Ordering::Relaxed);
    };
    let hooks = Hooks {
        progress: Some(&progress),
        ..Hooks::default()
    };
    let r = sweep::run_setup(&setup, &hooks).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), r.runs.len());

    let cancel = AtomicBool::new(false);
    let stop_after_first = |done: usize, _: usize| {
        if done >= 1 {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    let hooks = Hooks {
        progress: Some(&stop_after_first),
        cancel: Some(&cancel),
        threads: Some(1),
        ..Hooks::default()
    };
    assert_eq!(
        sweep::run_setup(&setup, &hooks).unwrap_err(),
        Error::Cancelled
    );
}

#[test]
fn csv_numbers_read_back_to_the_same_f64() {
    let setup = small_setup();
    let r = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    let csv = export::to_csv(&r);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(export::csv_header(false).as_str()));
    for (line, run) in lines.zip(&r.runs) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 10);
        assert_eq!(f[2].parse::<f64>().unwrap(), run.target.ax_mps2);
        match run.ay_corr_mps2 {
            Some(ay) => assert_eq!(f[3].parse::<f64>().unwrap(), ay),
            None => assert_eq!(f[3], ""),
        }
        assert_eq!(f[7], run.status.as_str());
    }
}
