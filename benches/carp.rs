//! Drop planning speed: the CARP and release window of one run-in, and the probability-of-reach
//! map (101 × 101 release points × 200 realisations, one core).
//!
//! Run: `cargo bench --profile fast --bench carp -- --warm-up-time 1 --measurement-time 5`.

use criterion::{criterion_group, criterion_main, Criterion};
use parafoil_planner::api::Prepared;
use parafoil_planner::drop_plan;
use std::hint::black_box;

fn prepared() -> Prepared {
    Prepared::from_json(include_str!("../examples/drop-static-line.json")).expect("example")
}

fn bench(c: &mut Criterion) {
    let p = prepared();
    let mut g = c.benchmark_group("drop planning");
    g.sample_size(10);
    g.bench_function("carp and window, 12 km run-in", |b| {
        b.iter(|| black_box(drop_plan::carp(black_box(&p)).expect("carp")))
    });
    g.bench_function("reach map 101x101 x 200", |b| {
        b.iter(|| black_box(drop_plan::reach_map(black_box(&p), None).expect("map")))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
