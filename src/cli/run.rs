//! `trackdyn run`: one time-domain simulation and its outputs.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use trackdyn::output::{csv_table, Staged};
use trackdyn::plot::{render, Chart};
use trackdyn::scenario::Scenario;
use trackdyn::simulation::{simulate, RunOutput};

/// Default output folder: `out/<scenario-stem>/`.
pub fn default_out(scenario: &Path) -> PathBuf {
    let stem = scenario
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    PathBuf::from("out").join(stem)
}

/// Load, build and simulate a scenario with a progress bar.
pub fn run_scenario(path: &Path, set: &[String], quiet: bool) -> Result<(Scenario, RunOutput)> {
    let sc = Scenario::load(path, set)?;
    let model = sc.build()?;
    let label = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let pb = super::progress(model.steps, quiet, &label);
    let out =
        simulate(&model, &sc.title, &mut |s| pb.set_position(s as u64)).with_context(|| {
            format!(
                "simulation of {} failed; no outputs were written",
                path.display()
            )
        })?;
    pb.finish_and_clear();
    Ok((sc, out))
}

/// Stage summary.json, history.csv and the run's figures into `dir`.
pub fn stage_outputs(out: &RunOutput, dir: &Path, staged: &mut Staged) -> Result<()> {
    staged.write(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&out.summary)?.as_bytes(),
    )?;
    let h = &out.history;
    staged.write(
        &dir.join("history.csv"),
        &csv_table(&h.names, h.data.rows().into_iter().map(|r| r.to_vec()))?,
    )?;
    for chart in run_charts(out) {
        let (name, chart) = chart;
        render(&chart, &dir.join(name), staged)?;
    }
    Ok(())
}

/// Index range of the samples within [t0, t1].
fn window(t: &[f64], t0: f64, t1: f64) -> std::ops::Range<usize> {
    let a = t.iter().position(|&x| x >= t0).unwrap_or(0);
    let b = t.iter().rposition(|&x| x <= t1).map_or(t.len(), |i| i + 1);
    a..b.max(a)
}

/// The counterparts of the paper's Figs. 5–8 for one run: the contact force
/// of every wheel over the whole run, and, around the largest impact (when
/// the peak exceeds 1.1 × static), the contact force, the displacements at
/// the contact, the track bed and the suspension forces of that wheel.
pub fn run_charts(out: &RunOutput) -> Vec<(&'static str, Chart)> {
    let h = &out.history;
    let s = &out.summary;
    let t: Vec<f64> = h.column("time_s").unwrap();
    let nw = s.static_wheel_load_n.len();
    let p0 = s.static_wheel_load_n[0];
    let col = |name: &str| h.column(name).unwrap();
    let mut charts = Vec::new();
    let mut cf = Chart::new(
        &format!("{}: contact force", s.title),
        "Time (s)",
        "Contact force factor P / P_static (-)",
    );
    for j in 1..=nw {
        let p: Vec<f64> = col(&format!("contact_force_n_w{j}"))
            .iter()
            .map(|v| v / s.static_wheel_load_n[j - 1])
            .collect();
        cf = cf.with(&format!("wheel {j}"), &t, &p);
    }
    charts.push(("contact_force", cf));
    let j = (0..nw)
        .max_by(|&a, &b| s.peak_factor[a].total_cmp(&s.peak_factor[b]))
        .unwrap_or(0)
        + 1;
    let impact = s.peak_factor[j - 1] > 1.1;
    let r = if impact {
        let tm = s.time_of_max_contact_force_s[j - 1];
        window(&t, tm - 0.012, tm + 0.038)
    } else {
        0..t.len()
    };
    let tw = &t[r.clone()];
    let scaled =
        |name: &str, f: f64| -> Vec<f64> { col(name)[r.clone()].iter().map(|v| v * f).collect() };
    let suffix = if impact {
        format!(" (wheel {j}, around the impact)")
    } else {
        format!(" (wheel {j})")
    };
    if impact {
        let cfi = Chart::new(
            &format!("Contact force factor{suffix}"),
            "Time (s)",
            "P / P_static (-)",
        )
        .with(
            &format!("wheel {j}"),
            tw,
            &scaled(
                &format!("contact_force_n_w{j}"),
                1.0 / s.static_wheel_load_n[j - 1],
            ),
        );
        charts.push(("contact_force_impact", cfi));
    }
    let disp = Chart::new(
        &format!("Displacements at the contact point{suffix}"),
        "Time (s)",
        "Displacement, downward (mm)",
    )
    .with(
        "wheel",
        tw,
        &scaled(&format!("wheel_displacement_m_w{j}"), 1e3),
    )
    .with(
        "rail under wheel",
        tw,
        &scaled(&format!("rail_displacement_m_w{j}"), 1e3),
    )
    .with(
        "irregularity depth",
        tw,
        &scaled(&format!("irregularity_m_w{j}"), 1e3),
    );
    charts.push(("displacement", disp));
    let mut layers = Chart::new(
        "Track bed at the monitored sleeper",
        "Time (s)",
        "Displacement, downward (mm)",
    );
    for l in ["sleeper", "ballast", "subballast"] {
        if h.column(&format!("{l}_displacement_m")).is_some() {
            layers = layers.with(l, tw, &scaled(&format!("{l}_displacement_m"), 1e3));
        }
    }
    charts.push(("track_layers", layers));
    if nw > 1 {
        let mut susp = Chart::new(
            &format!("Suspension force factors{suffix}"),
            "Time (s)",
            "Force / P_static (-), compression positive",
        );
        for name in [
            "secondary_1",
            "secondary_2",
            "primary_1",
            "primary_2",
            "primary_3",
            "primary_4",
        ] {
            susp = susp.with(
                &name.replace('_', " "),
                tw,
                &scaled(&format!("{name}_force_n"), 1.0 / p0),
            );
        }
        charts.push(("suspension", susp));
    }
    charts
}

/// `trackdyn run`.
pub fn main(scenario: &Path, out: Option<PathBuf>, set: &[String], quiet: bool) -> Result<()> {
    let (_, result) = run_scenario(scenario, set, quiet)?;
    let dir = out.unwrap_or_else(|| default_out(scenario));
    let mut staged = Staged::new();
    stage_outputs(&result, &dir, &mut staged)?;
    let files = staged.commit()?;
    if !quiet {
        let s = &result.summary;
        println!("{}", s.title);
        println!(
            "  {} DOF ({} rail modes, {} sleepers), {} steps of {:.1e} s in {:.2} s",
            s.dof_count, s.rail_modes, s.sleepers, s.steps, s.dt_s, s.wall_time_s
        );
        for j in 0..s.static_wheel_load_n.len() {
            println!(
                "  wheel {}: static {:.1} kN, max {:.1} kN ({:.3} x static), min {:.1} kN, contact lost {:.2} ms",
                j + 1,
                s.static_wheel_load_n[j] / 1e3,
                s.max_contact_force_n[j] / 1e3,
                s.peak_factor[j],
                s.min_contact_force_n[j] / 1e3,
                s.contact_loss_duration_s[j] * 1e3
            );
        }
        println!(
            "  track static stiffness {:.1} MN/m (mid-span), foundation in series {:.1} MN/m",
            s.track_static_stiffness_n_per_m / 1e6,
            s.foundation_series_stiffness_n_per_m / 1e6
        );
        println!("  wrote {} files to {}", files.len(), dir.display());
    }
    Ok(())
}
