//! Eigenanalysis and receptance against independent references.
mod common;

use faer::Mat;
use trackdyn::analysis::modes::{damped_roots, describe, undamped_modes, PINNED_PINNED};
use trackdyn::analysis::receptance::{
    coupled_receptance, log_grid, peaks, track_receptance, Response, TrackPoint,
};
use trackdyn::analysis::spectrum::dominant_frequency;
use trackdyn::model::linear::LinearSystem;
use trackdyn::model::rail::pinned_pinned_frequency_hz;
use trackdyn::solver::newmark::Newmark;
use trackdyn::solver::observe::{Control, Observer, StepView};
use trackdyn::solver::statics::static_equilibrium;

#[test]
fn wagon_on_rigid_track_matches_closed_form() {
    // Wheels held: the sprung block of the assembled wagon, through the same
    // eigen pipeline (undamped_modes) as the coupled system.
    let sc = common::load("newton-clark-1979", &[]);
    let w = sc.model.wagon.clone().unwrap();
    let model = sc.build().unwrap();
    let veh = &model.system.vehicle;
    let s = veh.sprung_dofs();
    let n = s.len();
    let lin = LinearSystem {
        mass: s.iter().map(|&i| veh.mass[i]).collect(),
        damping: Mat::zeros(n, n),
        stiffness: Mat::from_fn(n, n, |i, j| veh.stiffness[(s[i], s[j])]),
        contacts: vec![],
    };
    let modes = undamped_modes(&lin).unwrap();
    let expected = common::rigid_track_omega2(&w);
    for (k, e) in expected.iter().enumerate() {
        assert!(
            common::rel(modes.omega2[k], *e) < 1e-6,
            "mode {k}: {} vs {e}",
            modes.omega2[k]
        );
    }
}

fn small_model(set: &[&str]) -> trackdyn::simulation::Simulation {
    let mut all = vec!["track.sleepers=40", "excitation=[]", "run.duration_s=0.05"];
    all.extend_from_slice(set);
    common::load("newton-clark-1979", &all).build().unwrap()
}

#[test]
fn mode_shapes_are_mass_orthonormal_and_diagonalise_stiffness() {
    // The default model (1110 DOF): the size at which an unnormalised faer
    // eigensolve went wrong.
    let model = common::load("newton-clark-1979", &[]).build().unwrap();
    let lin = model.system.linearise(0.0);
    let modes = undamped_modes(&lin).unwrap();
    let n = lin.n_dofs();
    let phi = &modes.shapes;
    let mphi = Mat::from_fn(n, n, |i, j| lin.mass[i] * phi[(i, j)]);
    let ptmp = phi.transpose() * &mphi;
    let ptkp = phi.transpose() * &lin.stiffness * phi;
    let wmax = modes.omega2.iter().cloned().fold(0.0, f64::max);
    let (mut e_m, mut e_k) = (0.0f64, 0.0f64);
    for i in 0..n {
        for j in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            e_m = e_m.max((ptmp[(i, j)] - id).abs());
            let dk = if i == j { modes.omega2[i] } else { 0.0 };
            e_k = e_k.max((ptkp[(i, j)] - dk).abs() / wmax);
        }
    }
    eprintln!("n = {n}: max |ΦᵀMΦ − I| = {e_m:.2e}, max |ΦᵀKΦ − Ω²| / ω²_max = {e_k:.2e}");
    assert!(e_m < 1e-9 && e_k < 1e-9);
    // The element-wise strain energies (from which the labels come) add up
    // to ½ φᵀKφ of the assembled matrix, mode by mode.
    let info = describe(&model.system, &lin, &modes, 1e9);
    for (k, m) in info.iter().enumerate().step_by(37) {
        let phi_k: Vec<f64> = (0..n).map(|i| modes.shapes[(i, k)]).collect();
        let total: f64 = trackdyn::analysis::modes::strain_energies(&model.system, &lin, &phi_k)
            .iter()
            .sum();
        assert!(
            common::rel(total, 0.5 * ptkp[(k, k)]) < 1e-10,
            "mode {}: {total} vs {}",
            m.mode,
            0.5 * ptkp[(k, k)]
        );
    }
}

#[test]
fn damped_and_undamped_agree_without_damping() {
    let model = small_model(&common::UNDAMPED);
    let lin = model.system.linearise(0.0);
    let und = undamped_modes(&lin).unwrap();
    let roots = damped_roots(&model.system, &lin, false).unwrap();
    assert_eq!(roots.len(), lin.n_dofs(), "one conjugate pair per DOF");
    for (k, r) in roots.iter().enumerate() {
        assert!(
            !r.overdamped && r.damping_ratio.abs() < 1e-6,
            "root {k}: ζ = {}",
            r.damping_ratio
        );
        assert!(
            common::rel(r.frequency_hz, und.frequency_hz(k)) < 1e-6,
            "root {k}: {} vs {}",
            r.frequency_hz,
            und.frequency_hz(k)
        );
    }
}

/// A track on rigid supports: very stiff pads on a very stiff bed.
fn stiff_track() -> trackdyn::simulation::Simulation {
    common::load(
        "dong-1994",
        &[
            "pad.stiffness_n_per_m=2e10",
            "ballast_support.stiffness_n_per_m=2e11",
            "track.sleepers=60",
            "run.duration_s=0.01",
        ],
    )
    .build()
    .unwrap()
}

#[test]
fn pinned_pinned_mode_and_receptance_on_stiff_supports() {
    let model = stiff_track();
    let sys = &model.system;
    let d = sys.track.sleeper_positions[1] - sys.track.sleeper_positions[0];
    let fpp = pinned_pinned_frequency_hz(sys.track.rail.section, d);
    let lin = sys.linearise(0.0);
    let modes = undamped_modes(&lin).unwrap();
    let info = describe(sys, &lin, &modes, 3.0 * fpp);
    let pp = info
        .iter()
        .find(|m| m.label == PINNED_PINNED)
        .expect("a pinned-pinned mode");
    eprintln!(
        "pinned-pinned: eigen {:.1} Hz (node ratio {:.3}), Timoshenko {fpp:.1} Hz",
        pp.frequency_hz, pp.sleeper_node_ratio
    );
    assert!(common::rel(pp.frequency_hz, fpp) < 0.03);
}

#[test]
fn track_receptance_shows_pinned_pinned_at_mid_span_only() {
    // The paper's Table 4 track (flexible pads and bed): the track receptance
    // peaks near the pinned-pinned frequency at mid-span, not above a sleeper.
    let model = common::load("newton-clark-1979", &[]).build().unwrap();
    let t = &model.system.track;
    let d = t.sleeper_positions[1] - t.sleeper_positions[0];
    let fpp = pinned_pinned_frequency_hz(t.rail.section, d);
    let i = t.n_sleepers() / 2;
    let above = t.sleeper_positions[i];
    let mid = above - d / 2.0;
    let pts = [
        TrackPoint {
            name: "mid".into(),
            force_at: mid,
            response: Response::Rail(mid),
        },
        TrackPoint {
            name: "above".into(),
            force_at: above,
            response: Response::Rail(above),
        },
    ];
    let f = log_grid(0.8 * fpp, 1.2 * fpp, 401);
    let h = track_receptance(t, &pts, &f);
    let mid_peaks = peaks(&f, &h[0], 1.5);
    let above_peaks = peaks(&f, &h[1], 1.5);
    eprintln!("Timoshenko pinned-pinned {fpp:.1} Hz; mid-span peaks {mid_peaks:?}; above-sleeper peaks {above_peaks:?}");
    assert_eq!(mid_peaks.len(), 1);
    let (k, fp) = mid_peaks[0];
    assert!(common::rel(fp, fpp) < 0.03);
    assert!(
        h[0][k].norm() > 10.0 * h[1][k].norm(),
        "{} vs {}",
        h[0][k].norm(),
        h[1][k].norm()
    );
    assert!(above_peaks.is_empty());
}

#[test]
fn receptance_peaks_sit_at_eigenfrequencies() {
    // Lightly damped coupled system (every damper ÷ 1000, so that the
    // half-bandwidths stay below the ~1 Hz spacing of the finite track's bed
    // modes): every peak of the wheel receptance lies at an undamped
    // eigenfrequency within the grid resolution.
    let model = small_model(&[
        "pad.damping_n_s_per_m=70",
        "fastener.damping_n_s_per_m=0.4",
        "sleeper.damping_n_s_per_m=50",
        "ballast.damping_ratio=0.0004",
        "subballast.damping_ratio=0.0004",
        "subgrade.damping_n_s_per_m=31.15",
        "wagon.secondary_damping_n_s_per_m=30",
        "wagon.primary_damping_n_s_per_m=10",
    ]);
    let sys = &model.system;
    let lin = sys.linearise(0.0);
    let modes = undamped_modes(&lin).unwrap();
    let f = log_grid(1.0, 300.0, 3000);
    let step = (300.0f64).ln() / 2999.0;
    let (hw, _) = coupled_receptance(sys, &lin, 3, &f);
    let found = peaks(&f, &hw, 1.2);
    eprintln!("{} receptance peaks below 300 Hz", found.len());
    assert!(found.len() >= 4, "{found:?}");
    for (_, fp) in found {
        let nearest = (0..lin.n_dofs())
            .map(|k| (modes.frequency_hz(k) / fp).ln().abs())
            .fold(f64::MAX, f64::min);
        assert!(
            nearest <= 1.5 * step,
            "peak at {fp:.3} Hz is {:.2} grid steps from any mode",
            nearest / step
        );
    }
}

struct ForceLog(Vec<f64>);
impl Observer for ForceLog {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        self.0.push(v.contact_forces()[0]);
        Control::Continue
    }
}

#[test]
fn free_decay_in_the_time_domain_oscillates_at_a_labelled_mode() {
    // One wheel at rest on the track, kicked: its contact force rings at the
    // wheel-on-track (P2) mode of the linearised system.
    let sc = common::load("dong-1994", &["run.speed_kmh=0", "run.duration_s=0.01"]);
    let model = sc.build().unwrap();
    let sys = &model.system;
    let lin = sys.linearise(0.0);
    let modes = undamped_modes(&lin).unwrap();
    let info = describe(sys, &lin, &modes, 5000.0);
    let p2 = info
        .iter()
        .find(|m| m.label.starts_with("P2"))
        .expect("a P2 mode");
    let mut state = static_equilibrium(sys).unwrap();
    state.v[0] += 0.01;
    let mut log = ForceLog(Vec::new());
    Newmark::new(sys.clone(), model.settings.newmark, state)
        .unwrap()
        .run(40000, &mut [&mut log])
        .unwrap();
    let f = dominant_frequency(&log.0, 1.0 / model.settings.newmark.dt, 5.0).unwrap();
    eprintln!(
        "free decay {f:.2} Hz; P2 mode {:.2} Hz (ζ {:.3})",
        p2.frequency_hz, p2.damping_ratio
    );
    assert!(common::rel(f, p2.frequency_hz) < 0.03);
}

fn labelled(set: &[&str]) -> Vec<(String, f64)> {
    let model = common::load("newton-clark-1979", set).build().unwrap();
    let lin = model.system.linearise(0.0);
    let modes = undamped_modes(&lin).unwrap();
    let info = describe(&model.system, &lin, &modes, 800.0);
    trackdyn::analysis::modes::named_modes(&info)
        .into_iter()
        .filter(|m| m.label != "rail on pads")
        .map(|m| (m.label.clone(), m.frequency_hz))
        .collect()
}

#[test]
fn labelled_frequencies_converge_in_modes_and_length() {
    let base = labelled(&[]);
    let modes = labelled(&["track.rail_modes=800"]);
    let length = labelled(&["track.sleepers=200", "run.start_position_m=60"]);
    for (label, f) in &base {
        for (name, other) in [("2 x modes", &modes), ("2 x length", &length)] {
            let g = other
                .iter()
                .find(|(l, _)| l == label)
                .unwrap_or_else(|| panic!("{label} missing with {name}"))
                .1;
            eprintln!(
                "{label}: {f:.3} Hz, {name} {g:.3} Hz ({:+.3} %)",
                100.0 * (g / f - 1.0)
            );
            assert!(common::rel(g, *f) < 0.01, "{label} with {name}");
        }
    }
    for must in [
        "car body bounce",
        "car body pitch",
        "bogie bounce",
        "bogie pitch",
        "P2: wheelset on track",
        PINNED_PINNED,
    ] {
        assert!(
            base.iter().any(|(l, _)| l == must),
            "{must} not found: {base:?}"
        );
    }
}
