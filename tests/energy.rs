//! Conservation: with every damper zero and the wagon at rest on a perfect
//! rail, an initial wheel velocity sets the system vibrating; kinetic +
//! strain + Hertz energy − work of gravity stays constant.
mod common;

use trackdyn::solver::newmark::Newmark;
use trackdyn::solver::observe::{Control, Observer, StepView};
use trackdyn::solver::statics::static_equilibrium;

struct EnergyLog {
    every: usize,
    values: Vec<f64>,
}

impl Observer for EnergyLog {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        if v.step().is_multiple_of(self.every) {
            let sys = v.system();
            let nv = sys.vehicle.n_dofs();
            let s = v.state();
            self.values
                .push(sys.energy(s.t, &s.x[..nv], &s.v[..nv], &s.x[nv..], &s.v[nv..]));
        }
        Control::Continue
    }
}

fn undamped(extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = ["run.speed_kmh=0", "excitation=[]", "track.sleepers=40"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    v.extend(common::UNDAMPED.iter().map(|s| s.to_string()));
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

fn energy_drift(wheel_velocity: f64, dt: f64, steps: usize) -> (f64, f64) {
    let set = undamped(&[&format!("run.dt_s={dt}")]);
    let sc =
        trackdyn::scenario::Scenario::load(&common::analysis("newton-clark-1979"), &set).unwrap();
    let model = sc.build().unwrap();
    let sys = &model.system;
    let mut state = static_equilibrium(sys).unwrap();
    let wd = sys.vehicle.wheel_dofs[3];
    state.v[wd] += wheel_velocity;
    let kinetic0 = 0.5 * sys.vehicle.mass[wd] * wheel_velocity * wheel_velocity;
    let mut log = EnergyLog {
        every: 20,
        values: Vec::new(),
    };
    let nv = sys.vehicle.n_dofs();
    let e0 = sys.energy(
        0.0,
        &state.x[..nv],
        &state.v[..nv],
        &state.x[nv..],
        &state.v[nv..],
    );
    let mut nm = Newmark::new(sys.clone(), model.settings.newmark, state).unwrap();
    nm.run(steps, &mut [&mut log]).unwrap();
    let drift = log
        .values
        .iter()
        .map(|e| (e - e0).abs())
        .fold(0.0, f64::max);
    let swing = log.values.iter().cloned().fold(f64::MIN, f64::max)
        - log.values.iter().cloned().fold(f64::MAX, f64::min);
    (drift / kinetic0, swing / kinetic0)
}

#[test]
fn total_energy_is_conserved_without_damping() {
    // 0.02 m/s on the leading wheel (125 mJ), 20 ms: contact stays closed.
    let (drift, _) = energy_drift(0.02, 1e-5, 2000);
    eprintln!("relative energy drift {drift:.3e} of the injected kinetic energy");
    assert!(drift < 1e-6, "drift {drift:e}");
}

#[test]
fn energy_error_converges_with_the_time_step() {
    // The only non-conserving term is the trapezoidal work of the nonlinear
    // Hertz force: its error falls as Δt² (linear parts conserve exactly).
    let (d1, _) = energy_drift(0.3, 2e-5, 1000);
    let (d2, _) = energy_drift(0.3, 1e-5, 2000);
    eprintln!("large-amplitude drift: dt 2e-5 -> {d1:.3e}, dt 1e-5 -> {d2:.3e}");
    assert!(d2 < d1 / 3.0, "{d1:e} -> {d2:e}");
}
