//! Model cases shared by the validation suite and the tests: the beams of
//! the closed-form statics, the overrides that remove every damper, the
//! energy observer.

use crate::error::Result;
use crate::scenario::Scenario;
use crate::solver::newmark::Newmark;
use crate::solver::observe::{Control, Observer, StepView};
use crate::solver::statics::static_equilibrium;

/// Overrides that remove every damper of a four-layer wagon scenario
/// (Tables 4–6): the conservative system of the energy checks.
pub const UNDAMPED: [&str; 8] = [
    "pad.damping_n_s_per_m=0",
    "fastener.damping_n_s_per_m=0",
    "sleeper.damping_n_s_per_m=0",
    "ballast.damping_ratio=0",
    "subballast.damping_ratio=0",
    "subgrade.damping_n_s_per_m=0",
    "wagon.secondary_damping_n_s_per_m=0",
    "wagon.primary_damping_n_s_per_m=0",
];

const BEAM: &str = r#"
title = "beam"
[run]
speed_kmh = 0.0
duration_s = 0.001
[single_wheel]
wheel_mass_kg = 500.0
static_wheel_load_n = 100e3
[track]
layers = "two"
sleepers = SLEEPERS
sleeper_spacing_m = SPACING
rail_modes = MODES
end_margin_m = 0.0
[rail]
mass_per_length_kg_per_m = 56.0
area_m2 = 7.17e-3
youngs_modulus_pa = 2.07e11
shear_modulus_pa = SHEAR
second_moment_m4 = 2.35e-5
shear_coefficient = 0.34
[pad]
stiffness_n_per_m = PAD
damping_n_s_per_m = 0.0
[sleeper]
mass_kg = 50.0
[ballast_support]
stiffness_n_per_m = 1e13
damping_n_s_per_m = 0.0
[contact]
hertz_constant_n_per_m1_5 = 1e11
"#;

/// A single wheel at rest on a two-layer track of `sleepers` at
/// `spacing` (m) with `modes` rail modes, rail shear modulus `shear` (Pa;
/// 8.1e14 makes it an Euler beam) and pads of `pad` (N/m) on rigid ballast
/// springs: the closed-form beams of the statics checks.
pub fn beam(sleepers: usize, spacing: f64, modes: usize, shear: f64, pad: f64) -> Result<Scenario> {
    let text = BEAM
        .replace("SLEEPERS", &sleepers.to_string())
        .replace("SPACING", &spacing.to_string())
        .replace("MODES", &modes.to_string())
        .replace("SHEAR", &format!("{shear:e}"))
        .replace("PAD", &format!("{pad:e}"));
    Scenario::from_toml_str(&text, &[], "validation beam")
}

/// An observer of the total energy (kinetic + strain + Hertz − work of
/// gravity, `System::energy`) every `every` steps.
#[derive(Debug, Clone)]
pub struct EnergyLog {
    every: usize,
    /// The energy at each sample (J; the first at t = 0).
    pub values: Vec<f64>,
    /// The time of each sample (s).
    pub time: Vec<f64>,
}

impl EnergyLog {
    /// A log sampling every `every` steps, starting from `e0` (J) at t = 0.
    pub fn new(every: usize, e0: f64) -> Self {
        EnergyLog {
            every,
            values: vec![e0],
            time: vec![0.0],
        }
    }
}

impl Observer for EnergyLog {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        if v.step().is_multiple_of(self.every) {
            let sys = v.system();
            let nv = sys.vehicle.n_dofs();
            let s = v.state();
            self.values
                .push(sys.energy(s.t, &s.x[..nv], &s.v[..nv], &s.x[nv..], &s.v[nv..]));
            self.time.push(s.t);
        }
        Control::Continue
    }
}

/// The wagon of `scenario` (Example 2's) at rest with every damper zero, an initial velocity
/// on the leading wheel: the largest change of kinetic + strain + Hertz
/// energy − work of gravity over the injected kinetic energy, and the
/// time series.
pub fn energy_drift(
    scenario: &std::path::Path,
    wheel_velocity: f64,
    dt: f64,
    steps: usize,
) -> Result<(f64, EnergyLog)> {
    let mut set: Vec<String> = ["run.speed_kmh=0", "excitation=[]", "track.sleepers=40"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    set.extend(UNDAMPED.iter().map(|s| s.to_string()));
    set.push(format!("run.dt_s={dt}"));
    let model = Scenario::load(scenario, &set)?.build()?;
    let sys = &model.system;
    let mut state = static_equilibrium(sys)?;
    let wd = sys.vehicle.wheel_dofs[3];
    state.v[wd] += wheel_velocity;
    let kinetic0 = 0.5 * sys.vehicle.mass[wd] * wheel_velocity * wheel_velocity;
    let nv = sys.vehicle.n_dofs();
    let e0 = sys.energy(
        0.0,
        &state.x[..nv],
        &state.v[..nv],
        &state.x[nv..],
        &state.v[nv..],
    );
    let mut log = EnergyLog::new(20, e0);
    let mut nm = Newmark::new(sys.clone(), model.settings.newmark, state)?;
    nm.run(steps, &mut [&mut log])?;
    for e in log.values.iter_mut() {
        *e = (*e - e0) / kinetic0;
    }
    let drift = log.values.iter().map(|e| e.abs()).fold(0.0, f64::max);
    Ok((drift, log))
}

/// Example 1's wheel (the scenario `dong`) on a track of the same support
/// per metre with sleepers every `d` m (pads, sleepers and support scaled
/// by d / 0.79 m), on a moving window, over a sine profile of wavelength
/// `lambda` (m) and amplitude `a` (m) written to `file` (from −20 m, 40
/// samples a wavelength): where the moving-irregularity prediction is exact
/// but for the contact's nonlinearity. 0.6 s, every step recorded.
pub fn dense_sine_track(
    dong: &std::path::Path,
    d: f64,
    lambda: f64,
    a: f64,
    file: &std::path::Path,
) -> Result<Scenario> {
    use std::f64::consts::PI;
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::write(dir, e))?;
    }
    let mut text = String::from("x_m,z_m\n");
    let dx = lambda / 40.0;
    for i in 0..=((140.0 / dx) as usize) {
        let x = -20.0 + i as f64 * dx;
        text.push_str(&format!("{x},{}\n", a * (2.0 * PI * x / lambda).sin()));
    }
    std::fs::write(file, text).map_err(|e| crate::Error::write(file, e))?;
    let s = d / 0.79;
    let base = crate::scenario::read_limited(dong, 1 << 20)?;
    let scenario = format!(
        "{base}\n[[excitation]]\nkind = \"profile\"\nfile = {:?}\n",
        file.display().to_string()
    );
    let set: Vec<String> = vec![
        format!("track.sleeper_spacing_m={d}"),
        "track.window=true".into(),
        "track.end_margin_m=8".into(),
        format!("pad.stiffness_n_per_m={}", 200e6 * s),
        format!("pad.damping_n_s_per_m={}", 21.8e3 * s),
        format!("sleeper.mass_kg={}", 50.0 * s),
        format!("ballast_support.stiffness_n_per_m={}", 31.6e6 * s),
        format!("ballast_support.damping_n_s_per_m={}", 21.8e3 * s),
        "run.duration_s=0.6".into(),
        "output.record_every=1".into(),
        // The wheel starts well inside the profile (which begins at −20 m).
        "run.start_position_m=5".into(),
    ];
    Scenario::from_toml_str(
        &scenario.replace("sleepers = 100\n", ""),
        &set,
        "dense track",
    )
}

/// The rms about its mean of `x` over the samples with `t > t0`: the
/// rough-track convergence measure (the contact force once the run has
/// settled). NaN when no sample is left.
pub fn rms_after(t: &[f64], x: &[f64], t0: f64) -> f64 {
    let p: Vec<f64> = x
        .iter()
        .zip(t)
        .filter(|(_, &t)| t > t0)
        .map(|(p, _)| *p)
        .collect();
    let m = p.iter().sum::<f64>() / p.len() as f64;
    (p.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / p.len() as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine of amplitude 2 over whole periods has rms √2; the samples up
    /// to `t0` (here a spike) are left out.
    #[test]
    fn rms_after_is_the_rms_of_the_settled_part() {
        // 3000 samples after t0 = 1 s: 30 whole periods at 100 a period.
        let n = 4001;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / 1000.0).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t <= 1.0 {
                    1e6
                } else {
                    5.0 + 2.0 * (2.0 * std::f64::consts::PI * 10.0 * t).sin()
                }
            })
            .collect();
        let r = rms_after(&t, &x, 1.0);
        assert!((r - 2f64.sqrt()).abs() < 1e-9, "{r}");
        assert!(rms_after(&t, &x, 10.0).is_nan());
    }
}
