//! Benchmarks of the frequency-domain tools on Example 2 at the default
//! number of rail modes (300 modes, 910 DOF): all undamped modes, and a 2000-frequency
//! track receptance. The state-space (damped) eigenproblem takes several
//! seconds per call; `trackdyn modes` prints its time.
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use trackdyn::analysis::modes::{describe, undamped_modes};
use trackdyn::analysis::receptance::{log_grid, track_receptance, Response, TrackPoint};
use trackdyn::scenario::Scenario;

fn modes(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("analyses/newton-clark-1979.toml");
    let model = Scenario::load(&path, &[]).unwrap().build().unwrap();
    let sys = &model.system;
    let mut g = c.benchmark_group("example2_frequency_domain");
    g.sample_size(10);
    g.bench_function("linearise", |b| b.iter(|| sys.linearise(0.0)));
    let lin = sys.linearise(0.0);
    g.bench_function("all undamped modes (910 DOF)", |b| {
        b.iter(|| undamped_modes(&lin).unwrap())
    });
    let m = undamped_modes(&lin).unwrap();
    g.bench_function("labels of modes below 2 kHz", |b| {
        b.iter(|| describe(sys, &lin, &m, 2000.0))
    });
    let t = &sys.track;
    let x = t.sleeper_positions[50];
    let pts = [TrackPoint {
        name: "above".into(),
        force_at: x,
        response: Response::Rail(x),
    }];
    let f = log_grid(1.0, 5000.0, 2000);
    g.bench_function("track receptance, 2000 frequencies", |b| {
        b.iter(|| track_receptance(t, &pts, &f))
    });
    g.finish();
}

criterion_group!(benches, modes);
criterion_main!(benches);
