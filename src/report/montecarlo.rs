//! What `montecarlo` writes: `runs.csv` (one row per realisation),
//! `stats.json` (statistics, intervals, fits), the exceedance probability
//! of the largest contact force with the fitted distributions, and its
//! histogram with the fitted densities.

use statrs::distribution::{Continuous, ContinuousCDF, Gumbel, Normal};

use crate::batch::{MonteCarloStats, Realisation};
use crate::output::Files;
use crate::plot::{render, Chart};
use crate::Result;

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.9e}"))
}

/// Write the study's tables and figures.
pub fn write(
    runs: &[Realisation],
    stats: &MonteCarloStats,
    title: &str,
    dir: &mut dyn Files,
) -> Result<()> {
    let rows: Vec<Vec<String>> = runs
        .iter()
        .map(|r| {
            let mut row = vec![
                r.run.to_string(),
                r.seeds
                    .iter()
                    .map(|s| s.to_string())
                    .collect::<Vec<_>>()
                    .join(" "),
            ];
            row.extend(r.parameters.iter().map(|v| format!("{v:.9e}")));
            row.extend([
                format!("{:.9e}", r.max_contact_force_n),
                format!("{:.9e}", r.dynamic_factor),
                format!("{:.9e}", r.min_contact_force_n),
                format!("{:.9e}", r.contact_force_std_n),
                format!("{:.9e}", r.contact_loss_max_s),
                opt(r.p2_max_n),
            ]);
            row
        })
        .collect();
    let mut header = vec!["run".to_string(), "seeds".to_string()];
    header.extend(stats.parameters.iter().map(|p| p.key.clone()));
    header.extend(
        [
            "max_contact_force_n",
            "dynamic_factor",
            "min_contact_force_n",
            "contact_force_std_n",
            "contact_loss_max_s",
            "p2_max_n",
        ]
        .map(String::from),
    );
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    dir.write_records("runs", &header, &rows)?;
    dir.write_json("stats.json", stats)?;
    let Some(s) = &stats.max_contact_force_n else {
        return Ok(());
    };
    let mut x: Vec<f64> = runs.iter().map(|r| r.max_contact_force_n / 1e3).collect();
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    // Exceedance: the Weibull plotting position 1 − i/(n + 1).
    let pe: Vec<f64> = (0..x.len())
        .map(|i| 1.0 - (i + 1) as f64 / (n + 1.0))
        .collect();
    let (lo, hi) = (x[0], x[x.len() - 1]);
    let span = (hi - lo).max(1e-9);
    let grid: Vec<f64> = (0..=200)
        .map(|i| lo - 0.1 * span + 1.4 * span * i as f64 / 200.0)
        .collect();
    let mut exc = Chart::new(
        &format!(
            "{title}: exceedance of the largest contact force ({} runs)",
            x.len()
        ),
        "Largest contact force of a run (kN)",
        "Probability of exceedance (-)",
    )
    .log(false, true)
    .with_points("runs", &x, &pe);
    let mut hist = Chart::new(
        &format!("{title}: largest contact force ({} runs)", x.len()),
        "Largest contact force of a run (kN)",
        "Probability density (1/kN)",
    );
    // Histogram: √n bins (at least 5), drawn as steps.
    let bins = (n.sqrt().round() as usize).max(5);
    let w = span / bins as f64;
    let mut hx = Vec::new();
    let mut hy = Vec::new();
    for b in 0..bins {
        let (a, c) = (lo + b as f64 * w, lo + (b + 1) as f64 * w);
        let count = x
            .iter()
            .filter(|v| **v >= a && (**v < c || (b + 1 == bins && **v <= c)))
            .count() as f64;
        let d = count / (n * w);
        hx.extend([a, c]);
        hy.extend([d, d]);
    }
    hist = hist.with("histogram", &hx, &hy);
    if let Some(f) = s.normal {
        if let Ok(d) = Normal::new(f.location / 1e3, f.scale / 1e3) {
            let e: Vec<f64> = grid.iter().map(|v| d.sf(*v)).collect();
            let p: Vec<f64> = grid.iter().map(|v| d.pdf(*v)).collect();
            let label = format!("normal (KS p = {:.2})", f.ks_p_value);
            exc = exc.with(&label, &grid, &e);
            hist = hist.with(&label, &grid, &p);
        }
    }
    if let Some(f) = s.gumbel {
        if let Ok(d) = Gumbel::new(f.location / 1e3, f.scale / 1e3) {
            let e: Vec<f64> = grid.iter().map(|v| d.sf(*v)).collect();
            let p: Vec<f64> = grid.iter().map(|v| d.pdf(*v)).collect();
            let label = format!("Gumbel (KS p = {:.2})", f.ks_p_value);
            exc = exc.with(&label, &grid, &e);
            hist = hist.with(&label, &grid, &p);
        }
    }
    render(&exc, "exceedance", dir)?;
    render(&hist, "histogram", dir)?;
    Ok(())
}
