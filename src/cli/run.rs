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

/// The counterparts of the paper's Figs. 5–8 for one run.
pub fn run_charts(out: &RunOutput) -> Vec<(&'static str, Chart)> {
    let h = &out.history;
    let s = &out.summary;
    let t: Vec<f64> = h.column("time_s").unwrap();
    let nw = s.static_wheel_load_n.len();
    let p0 = s.static_wheel_load_n[0];
    let mut charts = Vec::new();
    let mut cf = Chart::new(
        &format!("{}: contact force", s.title),
        "Time (s)",
        "Contact force factor P / P_static (-)",
    );
    for j in 1..=nw {
        let p: Vec<f64> = h
            .column(&format!("contact_force_n_w{j}"))
            .unwrap()
            .iter()
            .map(|v| v / s.static_wheel_load_n[j - 1])
            .collect();
        cf = cf.with(&format!("wheel {j}"), &t, &p);
    }
    charts.push(("contact_force", cf));
    // Displacements at the contact of the wheel with the largest peak.
    let j = (0..nw)
        .max_by(|&a, &b| s.peak_factor[a].total_cmp(&s.peak_factor[b]))
        .unwrap_or(0)
        + 1;
    let mm =
        |name: String| -> Vec<f64> { h.column(&name).unwrap().iter().map(|v| v * 1e3).collect() };
    let disp = Chart::new(
        &format!("Wheel {j}: displacements at the contact point (downward positive)"),
        "Time (s)",
        "Displacement (mm)",
    )
    .with("wheel", &t, &mm(format!("wheel_displacement_m_w{j}")))
    .with(
        "rail under wheel",
        &t,
        &mm(format!("rail_displacement_m_w{j}")),
    )
    .with(
        "irregularity depth",
        &t,
        &mm(format!("irregularity_m_w{j}")),
    );
    charts.push(("displacement", disp));
    let mut layers = Chart::new(
        "Track bed at the monitored sleeper (downward positive)",
        "Time (s)",
        "Displacement (mm)",
    );
    for l in ["sleeper", "ballast", "subballast"] {
        if let Some(c) = h.column(&format!("{l}_displacement_m")) {
            layers = layers.with(l, &t, &c.iter().map(|v| v * 1e3).collect::<Vec<_>>());
        }
    }
    charts.push(("track_layers", layers));
    if nw > 1 {
        let mut susp = Chart::new(
            "Suspension force factors (compression positive)",
            "Time (s)",
            "Force / P_static (-)",
        );
        for name in [
            "secondary_1",
            "secondary_2",
            "primary_1",
            "primary_2",
            "primary_3",
            "primary_4",
        ] {
            if let Some(c) = h.column(&format!("{name}_force_n")) {
                susp = susp.with(
                    &name.replace('_', " "),
                    &t,
                    &c.iter().map(|v| v / p0).collect::<Vec<_>>(),
                );
            }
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
