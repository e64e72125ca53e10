//! Benchmarks of the time-domain core on the paper's Example 2 (Newton &
//! Clark 1979) at the default, converged number of rail modes.
//! `cargo bench` — report time per 1000 steps (dt = 1e-5 s, i.e. 10 ms of
//! simulated time) and the one-off costs (static solve, factorisation).
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use trackdyn::scenario::Scenario;
use trackdyn::solver::newmark::Newmark;
use trackdyn::solver::statics::static_equilibrium;

fn scenario(set: &[&str]) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("analyses/newton-clark-1979.toml");
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Scenario::load(&path, &set).unwrap()
}

fn steps(c: &mut Criterion) {
    let model = scenario(&[]).build().unwrap();
    let sys = &model.system;
    let start = static_equilibrium(sys).unwrap();
    let mut g = c.benchmark_group("example2");
    g.sample_size(20);
    // A state 0.4 ms before the leading wheel meets the indentation, so each
    // batch of 1000 steps covers the loss of contact and the impact.
    let mut nm = Newmark::new(sys.clone(), model.settings.newmark, start.clone()).unwrap();
    nm.run(4960, &mut []).unwrap();
    let pre_impact = nm.state().clone();
    g.bench_function("1000 steps (10 ms simulated, impact included)", |b| {
        b.iter_batched_ref(
            || {
                let mut n =
                    Newmark::new(sys.clone(), model.settings.newmark, pre_impact.clone()).unwrap();
                // Impulses and counters as in the run that reached this state.
                n.set_state(pre_impact.clone()).unwrap();
                n
            },
            |n| n.run(1000, &mut []).unwrap(),
            criterion::BatchSize::LargeInput,
        );
    });
    g.bench_function("static equilibrium", |b| {
        b.iter(|| static_equilibrium(sys).unwrap())
    });
    g.bench_function("Newmark factorisation", |b| {
        b.iter(|| Newmark::new(sys.clone(), model.settings.newmark, start.clone()).unwrap())
    });
    g.finish();
}

fn modes_scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("steps_vs_rail_modes");
    g.sample_size(10);
    for nc in [120usize, 200, 400, 800] {
        let model = scenario(&[&format!("track.rail_modes={nc}")])
            .build()
            .unwrap();
        let sys = &model.system;
        let start = static_equilibrium(sys).unwrap();
        g.bench_function(format!("1000 steps, {nc} modes"), |b| {
            b.iter_batched_ref(
                || Newmark::new(sys.clone(), model.settings.newmark, start.clone()).unwrap(),
                |n| n.run(1000, &mut []).unwrap(),
                criterion::BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, steps, modes_scaling);
criterion_main!(benches);
