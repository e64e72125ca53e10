//! Cost of a time step against the track size: N_s sleepers at 3 modes per
//! bay, and N_c at 100 sleepers; median of 3 timings of 2000 steps, one
//! core. Writes `figures/performance/step_scaling.{csv,png,svg}` and prints
//! the fitted exponent of time per step against the number of DOFs.
//!
//! `cargo run --release --example scaling` (about a minute); with
//! `-- --replot` the figure is drawn again from the CSV without timing.

use std::path::PathBuf;
use std::time::Instant;

use trackdyn::output::{Files, OutputDir};
use trackdyn::plot::{render, Chart, FigureStyle, Styled};
use trackdyn::report::tables::csv_table;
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

/// The rows of a `step_scaling.csv` written before (`--replot`).
fn read_rows(path: &std::path::Path) -> trackdyn::Result<Vec<Vec<f64>>> {
    let text = std::fs::read_to_string(path).map_err(|cause| trackdyn::Error::Read {
        path: path.display().to_string(),
        cause,
    })?;
    let mut rows = Vec::new();
    for (k, rec) in csv::Reader::from_reader(text.as_bytes())
        .records()
        .enumerate()
    {
        let rule = "four numbers: sleepers, rail_modes, dofs, us_per_step";
        let at = || format!("{}: line {}", path.display(), k + 2);
        let rec = rec.map_err(|e| trackdyn::Error::invalid(at(), e, rule))?;
        let row: Vec<f64> = rec.iter().filter_map(|v| v.parse().ok()).collect();
        if row.len() != 4 {
            return Err(trackdyn::Error::invalid(at(), rec.as_slice(), rule));
        }
        rows.push(row);
    }
    Ok(rows)
}

fn main() -> trackdyn::Result<()> {
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("figures/performance");
    // `--replot`: the figure again from the committed timings (a change
    // of the figure style need not re-time the machine).
    let rows = if std::env::args().any(|a| a == "--replot") {
        read_rows(&out.join("step_scaling.csv"))?
    } else {
        let mut rows = Vec::new();
        for ns in [25usize, 50, 100, 200, 400, 800] {
            let (dofs, t) = time_per_step(ns, 3 * ns)?;
            println!(
                "N_s = {ns:4}, N_c = {:5}: {dofs:5} DOF, {:.2} us per step",
                3 * ns,
                t * 1e6
            );
            rows.push(vec![ns as f64, (3 * ns) as f64, dofs as f64, t * 1e6]);
        }
        for nc in [100usize, 200, 300, 400, 600, 800, 1600] {
            let (dofs, t) = time_per_step(100, nc)?;
            println!(
                "N_s =  100, N_c = {nc:5}: {dofs:5} DOF, {:.2} us per step",
                t * 1e6
            );
            rows.push(vec![100.0, nc as f64, dofs as f64, t * 1e6]);
        }
        rows
    };
    // The first block varies N_s with N_c = 3 N_s, the second N_c at 100
    // sleepers.
    let split = rows
        .iter()
        .position(|r| r[1] != 3.0 * r[0])
        .unwrap_or(rows.len());
    let pts = |rs: &[Vec<f64>]| -> Vec<(f64, f64)> { rs.iter().map(|r| (r[2], r[3])).collect() };
    let (by_ns, by_nc) = (pts(&rows[..split]), pts(&rows[split..]));
    let (e1, e2) = (exponent(&by_ns), exponent(&by_nc));
    println!("time per step ~ DOF^{e1:.2} (N_s varied, N_c = 3 N_s), ~ DOF^{e2:.2} (N_c varied, N_s = 100)");
    let mut dir = Styled::new(OutputDir::create(&out)?, FigureStyle::default());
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
        &format!(
            "Cost of a time step (one core): log-log slope {e1:.2} with the track, {e2:.2} with the rail modes"
        ),
        "Degrees of freedom",
        "Time per step (µs)",
    )
    .log(true, true)
    .with_points("25 … 800 sleepers, 3 rail modes per sleeper", &x1, &y1)
    .with_points("100 sleepers, 100 … 1600 rail modes", &x2, &y2);
    render(&chart, "step_scaling", &mut dir)?;
    dir.files.publish()?;
    Ok(())
}
