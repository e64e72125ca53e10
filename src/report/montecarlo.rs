//! What `montecarlo` writes: `runs.csv` (one row per realisation),
//! `stats.json` and `stats.md` (statistics, intervals, fits, warnings), and
//! for each quantity asked for (`--quantity`, default the largest contact
//! force) its exceedance probability with the fitted distributions and its
//! histogram with the fitted densities.

use statrs::distribution::{Continuous, ContinuousCDF, Gumbel, Normal};

use std::fmt::Write as _;

use crate::batch::{MonteCarloStats, Quantity, QuantityStats, Realisation};
use crate::plot::FigureFiles;
use crate::plot::{render, Chart};
use crate::report::Tables;
use crate::Result;

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| crate::numeric::sci(x, 9))
}

/// Write the study's tables and figures.
pub fn write(
    runs: &[Realisation],
    stats: &MonteCarloStats,
    title: &str,
    dir: &mut dyn FigureFiles,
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
            row.extend(r.parameters.iter().map(|v| crate::numeric::sci(*v, 9)));
            row.extend([
                crate::numeric::sci(r.max_contact_force_n, 9),
                crate::numeric::sci(r.dynamic_factor, 9),
                crate::numeric::sci(r.min_contact_force_n, 9),
                crate::numeric::sci(r.contact_force_std_n, 9),
                crate::numeric::sci(r.contact_loss_max_s, 9),
                opt(r.p2_max_n),
                opt(r.p1_max_n),
                opt(r.secondary_force_max_n),
                opt(r.primary_force_max_n),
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
            "p1_max_n",
            "secondary_force_max_n",
            "primary_force_max_n",
        ]
        .map(String::from),
    );
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    dir.write_records("runs", &header, &rows)?;
    dir.write_json("stats.json", stats)?;
    dir.write("stats.md", stats_md(stats, title).as_bytes())?;
    for q in &stats.quantities {
        quantity_figures(runs, q, title, dir)?;
    }
    Ok(())
}

/// The exceedance and histogram figures of one quantity: `exceedance` and
/// `histogram` for the largest contact force, `exceedance_<name>` and
/// `histogram_<name>` for the others.
fn quantity_figures(
    runs: &[Realisation],
    q: &QuantityStats,
    title: &str,
    dir: &mut dyn FigureFiles,
) -> Result<()> {
    let Some(s) = &q.summary else {
        return Ok(());
    };
    let quantity = q.quantity;
    let (scale, unit) = quantity.display_unit();
    let words = quantity.words();
    let axis = format!(
        "{}{} of a run ({unit})",
        words[..1].to_uppercase(),
        &words[1..]
    );
    let density = if unit == "-" {
        "Probability density (-)".to_string()
    } else {
        format!("Probability density (1/{unit})")
    };
    let mut x: Vec<f64> = runs
        .iter()
        .filter_map(|r| quantity.of(r))
        .map(|v| v * scale)
        .collect();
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
        &format!("{title}: exceedance of the {words} ({} runs)", x.len()),
        &axis,
        "Probability of exceedance (-)",
    )
    .log(false, true)
    .with_points("runs", &x, &pe);
    let mut hist = Chart::new(
        &format!("{title}: {words} ({} runs)", x.len()),
        &axis,
        &density,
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
        if let Ok(d) = Normal::new(f.location * scale, f.scale * scale) {
            let e: Vec<f64> = grid.iter().map(|v| d.sf(*v)).collect();
            let p: Vec<f64> = grid.iter().map(|v| d.pdf(*v)).collect();
            let label = format!("normal (KS p = {:.2})", f.ks_p_value);
            exc = exc.with(&label, &grid, &e);
            hist = hist.with(&label, &grid, &p);
        }
    }
    if let Some(f) = s.gumbel {
        if let Ok(d) = Gumbel::new(f.location * scale, f.scale * scale) {
            let e: Vec<f64> = grid.iter().map(|v| d.sf(*v)).collect();
            let p: Vec<f64> = grid.iter().map(|v| d.pdf(*v)).collect();
            let label = format!("Gumbel (KS p = {:.2})", f.ks_p_value);
            exc = exc.with(&label, &grid, &e);
            hist = hist.with(&label, &grid, &p);
        }
    }
    let suffix = match quantity {
        Quantity::MaxContactForce => String::new(),
        q => format!("_{}", q.name()),
    };
    render(&exc, &format!("exceedance{suffix}"), dir)?;
    render(&hist, &format!("histogram{suffix}"), dir)?;
    Ok(())
}

/// `stats.md`: each quantity's statistics in its display unit, the
/// sampled parameters, the warnings.
fn stats_md(stats: &MonteCarloStats, title: &str) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "# Monte Carlo: {title}
"
    );
    let _ = writeln!(
        m,
        "{} runs, master seed {}. Means with the Student-t 95 % interval; percentiles between order statistics (numpy's default) with their distribution-free 95 % interval; normal and Gumbel fits with the Kolmogorov–Smirnov p-value (conservative: fitted on the same sample). Full precision in `stats.json`, every run in `runs.csv`.\n",
        stats.runs, stats.seed
    );
    if !stats.warnings.is_empty() {
        let _ = writeln!(m, "## Warnings\n");
        for w in &stats.warnings {
            let _ = writeln!(m, "- {w}");
        }
        let _ = writeln!(m);
    }
    let _ = writeln!(m, "## Quantities\n");
    let ci = |e: &crate::analysis::statistics::Estimate, k: f64| match e.ci95 {
        Some((a, b)) => format!("{:.4} [{:.4}, {:.4}]", e.value * k, a * k, b * k),
        None => format!("{:.4}", e.value * k),
    };
    for q in &stats.quantities {
        let (k, unit) = q.quantity.display_unit();
        let _ = writeln!(
            m,
            "### {} (`{}`, {unit})\n",
            q.quantity.words(),
            q.quantity.name()
        );
        let Some(s) = &q.summary else {
            let _ = writeln!(m, "No run has a value.\n");
            continue;
        };
        let _ = writeln!(m, "| statistic | value |\n|---|---|");
        let _ = writeln!(
            m,
            "| runs with a value | {} of {} |",
            q.runs_with_value, stats.runs
        );
        let _ = writeln!(m, "| mean [95 % CI] | {} |", ci(&s.mean, k));
        let _ = writeln!(m, "| standard deviation | {:.4} |", s.std * k);
        let cov = s.std / s.mean.value.abs();
        let _ = writeln!(m, "| coefficient of variation | {cov:.4} |");
        let _ = writeln!(m, "| min, max | {:.4}, {:.4} |", s.min * k, s.max * k);
        for (p, e) in &s.percentiles {
            let _ = writeln!(m, "| percentile {p} % | {} |", ci(e, k));
        }
        for (name, f) in [("normal", s.normal), ("Gumbel", s.gumbel)] {
            if let Some(f) = f {
                let _ = writeln!(
                    m,
                    "| {name} fit (location, scale; KS p) | {:.4}, {:.4}; {:.3} |",
                    f.location * k,
                    f.scale * k,
                    f.ks_p_value
                );
            }
        }
        for (p, c) in stats.parameters.iter().zip(&q.correlations) {
            if let Some(c) = c {
                let _ = writeln!(m, "| correlation with `{}` | {c:.4} |", p.key);
            }
        }
        let _ = writeln!(m);
    }
    if !stats.parameters.is_empty() {
        let _ = writeln!(m, "## Sampled parameters\n");
        let _ = writeln!(
            m,
            "| key | distribution | sample mean | sample std |\n|---|---|---|---|"
        );
        for p in &stats.parameters {
            let (mean, std) = p
                .sample
                .as_ref()
                .map_or((f64::NAN, f64::NAN), |s| (s.mean.value, s.std));
            let _ = writeln!(m, "| `{}` | {:?} | {mean:.4e} | {std:.4e} |", p.key, p.dist);
        }
    }
    m
}

/// The console's summary of `stats`: each summarised quantity's mean, its
/// 95 % interval, spread and p99, one a line.
pub fn console_lines(stats: &MonteCarloStats) -> Vec<String> {
    let mut lines = Vec::new();
    for q in &stats.quantities {
        let Some(s) = &q.summary else { continue };
        let (k, unit) = q.quantity.display_unit();
        let ci = s.mean.ci95.unwrap_or((f64::NAN, f64::NAN));
        lines.push(format!(
            "{}: mean {:.4} {unit} (95 % CI {:.4}–{:.4}), std {:.4}, p99 {:.4} ({} runs)",
            q.quantity.words(),
            s.mean.value * k,
            ci.0 * k,
            ci.1 * k,
            s.std * k,
            s.percentiles[2].1.value * k,
            q.runs_with_value
        ));
    }
    lines
}
