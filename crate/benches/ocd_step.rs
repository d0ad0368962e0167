//! µs per step of the OCD model for each tire model, in S1-like driving (spec §10.3: 20 m/s,
//! 150 N m on each rear wheel, 0.05 rad steering request), h = 0.8 ms.
//!
//! Each iteration is one batch of `STEPS` steps from a fresh reset, so the measured driving
//! covers the whole step-steer transient and the steady turn; criterion's time per iteration
//! divided by `STEPS` is the time per step.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use gggv::model::ocd::scenario::start_s1;
use gggv::model::ocd::{OcdModel, BUILTIN_NAMES};
use gggv::model::VehicleModel;

const STEPS: u64 = 1250;

fn s1_model(name: &str) -> OcdModel {
    let mut m = OcdModel::builtin(name).expect("built-in parameter set");
    start_s1(&mut m, 150.0, 0.05);
    m
}

fn ocd_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("ocd_step");
    group.throughput(Throughput::Elements(STEPS));
    for name in BUILTIN_NAMES {
        group.bench_function(name, |b| {
            b.iter_batched_ref(
                || s1_model(name),
                |m| {
                    for _ in 0..STEPS {
                        m.step(0.0008);
                    }
                    std::hint::black_box(m.outputs())
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, ocd_step);
criterion_main!(benches);
