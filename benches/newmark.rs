//! Benchmarks of the time-domain core: the paper's Example 2 (Newton &
//! Clark 1979) at the default number of rail modes, the scaling of a step
//! with the track size, the rough-track window run, and the generation of a
//! random profile. `cargo bench --bench newmark`.
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use trackdyn::model::excitation::profile::{Generation, Method};
use trackdyn::model::excitation::roughness::Spectrum;
use trackdyn::scenario::Scenario;
use trackdyn::simulation::Simulation;
use trackdyn::solver::statics::static_equilibrium;

fn sim(name: &str, set: &[&str]) -> Simulation {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("analyses/{name}.toml"));
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Scenario::load(&path, &set).unwrap().build().unwrap()
}

fn steps(c: &mut Criterion) {
    let s = sim("newton-clark-1979", &[]);
    let mut g = c.benchmark_group("example2");
    g.sample_size(20);
    // From 0.4 ms before the leading wheel meets the indentation, so that
    // each batch of 1000 steps covers the loss of contact and the impact.
    let mut nm = s.integrator().unwrap();
    nm.run(4960, &mut []).unwrap();
    let pre_impact = nm.state().clone();
    g.bench_function("1000 steps (10 ms simulated, impact included)", |b| {
        b.iter_batched_ref(
            || {
                let mut n = s.integrator().unwrap();
                n.set_state(pre_impact.clone()).unwrap();
                n
            },
            |n| n.run(1000, &mut []).unwrap(),
            BatchSize::LargeInput,
        );
    });
    g.bench_function("static equilibrium", |b| {
        b.iter(|| static_equilibrium(&s.system).unwrap())
    });
    g.bench_function("integrator set-up (statics and factorisation)", |b| {
        b.iter(|| s.integrator().unwrap())
    });
    g.finish();
}

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("step_scaling");
    g.sample_size(10);
    for (ns, per_bay) in [
        (25usize, 4.0),
        (50, 4.0),
        (100, 4.0),
        (200, 4.0),
        (400, 4.0),
        (100, 2.0),
        (100, 8.0),
    ] {
        let s = sim(
            "newton-clark-1979",
            &[
                &format!("track.sleepers={ns}"),
                &format!("track.modes_per_bay={per_bay}"),
                "excitation=[]",
                "run.duration_s=0.01",
                "track.end_margin_m=0",
            ],
        );
        g.bench_function(
            format!(
                "1000 steps, N_s = {ns}, N_c = {}",
                (per_bay * ns as f64) as usize
            ),
            |b| {
                b.iter_batched_ref(
                    || s.integrator().unwrap(),
                    |n| n.run(1000, &mut []).unwrap(),
                    BatchSize::LargeInput,
                )
            },
        );
    }
    g.finish();
}

fn rough(c: &mut Criterion) {
    let mut g = c.benchmark_group("rough_track");
    g.sample_size(10);
    let s = sim(
        "rough-track-fra4",
        &["run.speed_kmh=100", "run.distance_m=1000"],
    );
    g.bench_function("1000 steps of the 1 km run (window of 39 sleepers)", |b| {
        b.iter_batched_ref(
            || s.integrator().unwrap(),
            |n| n.run(1000, &mut []).unwrap(),
            BatchSize::LargeInput,
        )
    });
    let gen = Generation {
        spectrum: Spectrum::named("fra4").unwrap(),
        min_wavelength_m: 0.1,
        max_wavelength_m: 30.0,
        spacing_m: 0.001,
        length_m: 1000.0,
        start_m: 0.0,
        seed: 1,
        stream: 0,
        method: Method::Fft,
        cosines: 0,
        random_amplitudes: false,
    };
    g.bench_function("1 km of FRA class 4 profile at 1 mm (inverse FFT)", |b| {
        b.iter(|| gen.generate())
    });
    g.finish();
}

criterion_group!(benches, steps, scaling, rough);
criterion_main!(benches);
