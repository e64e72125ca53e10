//! Cost of a time step against the track size: N_s sleepers at 3 modes per
//! bay, and N_c at 100 sleepers; median of 3 timings of 2000 steps, one
//! core. Writes `figures/performance/step_scaling.{csv,png,svg}` and prints
//! the fitted exponent of time per step against the number of DOFs.
//!
//! `cargo run --release --example scaling` (about a minute).

use std::path::PathBuf;
use std::time::Instant;

use trackdyn::output::{csv_table, Files, OutputDir};
use trackdyn::plot::{render, Chart};
use trackdyn::scenario::Scenario;

fn time_per_step(ns: usize, nc: usize) -> trackdyn::Result<(usize, f64)> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("analyses/newton-clark-1979.toml");
    let set: Vec<String> = [
        format!("track.sleepers={ns}"),
        format!("track.rail_modes={nc}"),
        "excitation=[]".into(),
        "run.duration_s=0.05".into(),
        "track.end_margin_m=0".into(),
    ]
    .into();
    let sim = Scenario::load(&path, &set)?.build()?;
    let mut times = Vec::new();
    for _ in 0..3 {
        let mut nm = sim.integrator()?;
        let t0 = Instant::now();
        nm.run(2000, &mut [])?;
        times.push(t0.elapsed().as_secs_f64() / 2000.0);
    }
    times.sort_by(f64::total_cmp);
    Ok((sim.system.n_dofs(), times[1]))
}

/// Least-squares slope of log t against log n.
fn exponent(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = pts.iter().map(|(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn main() -> trackdyn::Result<()> {
    let mut rows = Vec::new();
    let mut by_ns = Vec::new();
    for ns in [25usize, 50, 100, 200, 400, 800] {
        let (dofs, t) = time_per_step(ns, 3 * ns)?;
        println!(
            "N_s = {ns:4}, N_c = {:5}: {dofs:5} DOF, {:.2} us per step",
            3 * ns,
            t * 1e6
        );
        rows.push(vec![ns as f64, (3 * ns) as f64, dofs as f64, t * 1e6]);
        by_ns.push((dofs as f64, t * 1e6));
    }
    let mut by_nc = Vec::new();
    for nc in [100usize, 200, 300, 400, 600, 800, 1600] {
        let (dofs, t) = time_per_step(100, nc)?;
        println!(
            "N_s =  100, N_c = {nc:5}: {dofs:5} DOF, {:.2} us per step",
            t * 1e6
        );
        rows.push(vec![100.0, nc as f64, dofs as f64, t * 1e6]);
        by_nc.push((dofs as f64, t * 1e6));
    }
    let (e1, e2) = (exponent(&by_ns), exponent(&by_nc));
    println!("time per step ~ DOF^{e1:.2} (N_s varied, N_c = 3 N_s), ~ DOF^{e2:.2} (N_c varied, N_s = 100)");
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("figures/performance");
    let mut dir = OutputDir::create(&out)?;
    dir.write(
        "step_scaling.csv",
        &csv_table(
            &["sleepers", "rail_modes", "dofs", "us_per_step"].map(String::from),
            rows.into_iter(),
        )?,
    )?;
    let (x1, y1): (Vec<f64>, Vec<f64>) = by_ns.iter().cloned().unzip();
    let (x2, y2): (Vec<f64>, Vec<f64>) = by_nc.iter().cloned().unzip();
    let chart = Chart::new(
        &format!("Cost of a time step (one core): ~ DOF^{e1:.2} with N_s, ~ DOF^{e2:.2} with N_c"),
        "Degrees of freedom",
        "Time per step (µs)",
    )
    .log(true, true)
    .with_points("N_s = 25 … 800, N_c = 3 N_s", &x1, &y1)
    .with_points("N_s = 100, N_c = 100 … 1600", &x2, &y2);
    render(&chart, "step_scaling", &mut dir)?;
    dir.publish()?;
    Ok(())
}
