//! Several vehicles in one run (`Vehicle::train`), coupled only through the
//! track: a train of one is the wagon bit for bit, and close together the
//! static state is the superposition of each wagon's (the track is linear).
mod common;

use trackdyn::model::wagon::Vehicle;
use trackdyn::simulation::Simulation;
use trackdyn::solver::statics::static_equilibrium;

/// Example 2 on a 200-sleeper track (158 m), its indentation at 120 m.
fn long_example2(extra: &[&str]) -> Simulation {
    let mut set = vec![
        "track.sleepers=200",
        "excitation.0.position_m=120.0",
        "output.record_every=1",
    ];
    set.extend_from_slice(extra);
    common::load("newton-clark-1979", &set).build().unwrap()
}

/// `sim` with the wagon repeated at `offsets` (m from the first).
fn with_train(sim: &Simulation, offsets: &[f64]) -> Simulation {
    let v = &sim.system.vehicle;
    // The rear vehicle first: the leading wheel stays the last.
    let parts: Vec<(usize, Vehicle, f64)> = offsets
        .iter()
        .enumerate()
        .rev()
        .map(|(k, &o)| (k + 1, v.clone(), o))
        .collect();
    let mut t = sim.clone();
    t.system.vehicle = Vehicle::train(&parts);
    t
}

#[test]
fn a_train_of_one_is_the_wagon_bit_for_bit() {
    let sim = long_example2(&["run.duration_s=0.03"]);
    let one = with_train(&sim, &[0.0]);
    let (a, b) = (sim.run(&mut []).unwrap(), one.run(&mut []).unwrap());
    assert!(a
        .history
        .data
        .iter()
        .zip(b.history.data.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits()));
}

#[test]
fn close_together_the_static_state_is_the_superposition_of_each_wagon_s() {
    // 14 m apart (centre to centre): the basins overlap. The track is
    // linear, so the rail under every wheel sags by the sum of what each
    // wagon alone makes, minus the track's own weight counted twice.
    let sim = long_example2(&[]);
    let train = with_train(&sim, &[0.0, -14.0]);
    let second = {
        let mut s = sim.clone();
        s.system.start_position -= 14.0;
        s
    };
    let nobody = {
        let mut s = sim.clone();
        s.system.vehicle = Vehicle::single_wheel(1.0, 1e-9);
        s
    };
    let rail = |s: &Simulation, x: f64| -> f64 {
        let st = static_equilibrium(&s.system).unwrap();
        let nv = s.system.vehicle.n_dofs();
        let nc = s.system.track.n_modes();
        let mut sh = vec![0.0; nc];
        s.system.track.rail.deflection_shapes(x, &mut sh);
        sh.iter().zip(&st.x[nv..nv + nc]).map(|(a, b)| a * b).sum()
    };
    let mut worst = 0.0f64;
    for j in 0..8 {
        let x = train.system.local_position(j, 0.0);
        let both = rail(&train, x);
        let sum = rail(&sim, x) + rail(&second, x) - rail(&nobody, x);
        worst = worst.max((both - sum).abs() / both.abs());
    }
    eprintln!("static rail under the wheels against superposition: {worst:.1e}");
    assert!(worst < 1e-9, "{worst:e}");
}

#[test]
fn two_wagons_far_apart_run_as_alone_to_the_modal_truncation() {
    // The second wagon 60 m behind the first (48 m between the nearest
    // wheels), rolling on smooth track before the first meets the
    // indentation. The track's static basin has decayed by e^{-48 β} there
    // (β ≈ 1 /m): what is left of their interaction is the modal
    // truncation's, the rail modes' sums of a step operator whose inverse is
    // nearly local (mass-dominated) ringing along the rail. Measured, as a
    // fraction of the static wheel load: 1.2e-4 at 2 modes per bay,
    // 7.6e-5 at 4, 2.3e-5 at 8 (and 1.8e-4, 4.7e-5, 6.7e-6 at 100 m): it
    // converges away with the modes.
    let difference = |modes_per_bay: &str| -> f64 {
        let m = format!("track.modes_per_bay={modes_per_bay}");
        let sim = long_example2(&["run.duration_s=0.03", "excitation.0.position_m=130.0", &m]);
        let train = with_train(&sim, &[0.0, -60.0]);
        let (a, b) = (sim.run(&mut []).unwrap(), train.run(&mut []).unwrap());
        let p0 = a.summary.static_wheel_load_n[0];
        let mut worst = 0.0f64;
        for j in 0..4 {
            // The leading wagon's wheels are the train's last four.
            let (x, y) = (
                a.history
                    .column(&format!("contact_force_n_w{}", j + 1))
                    .unwrap(),
                b.history
                    .column(&format!("contact_force_n_v1a{}", j + 1))
                    .unwrap(),
            );
            for (p, q) in x.iter().zip(&y) {
                worst = worst.max((p - q).abs() / p0);
            }
        }
        worst
    };
    let (d4, d8) = (difference("4.0"), difference("8.0"));
    eprintln!("leading wagon, train against alone: {d4:.2e} (4 modes per bay), {d8:.2e} (8)");
    assert!(d8 < 4e-5, "{d8:e}");
    assert!(d8 < 0.5 * d4, "{d4:e} {d8:e}");
}

#[test]
fn two_uncoupled_wagons_on_a_stiff_track_have_each_body_mode_twice() {
    // Both wagons far from the rail's ends, the second a whole number of
    // bays (38 × 0.79 m) behind the first, so that its wheels stand where
    // the first's do within their bays (30 m apart they stand elsewhere,
    // and the track under them differs: the body modes then split by up to
    // 1e-4).
    let sim = long_example2(&[
        "pad.stiffness_n_per_m=5e11",
        "subgrade.modulus_n_per_m3=5e12",
        "track.sleepers=120",
        "excitation.0.position_m=70.0",
        "run.duration_s=0.05",
    ]);
    let modes = |s: &Simulation| -> Vec<f64> {
        trackdyn::analysis::modes::ModalAnalysis::compute(&s.system, 20.0, false)
            .unwrap()
            .info
            .iter()
            .map(|i| i.frequency_hz)
            .collect()
    };
    let fa = modes(&sim);
    let fb = modes(&with_train(&sim, &[0.0, -38.0 * 0.79]));
    assert_eq!(fb.len(), 2 * fa.len(), "{fa:?} {fb:?}");
    let mut worst = 0.0f64;
    for (k, fk) in fa.iter().enumerate() {
        for f2 in [fb[2 * k], fb[2 * k + 1]] {
            worst = worst.max((f2 / fk - 1.0).abs());
        }
    }
    eprintln!("body modes of the pair against one wagon: {worst:.1e}");
    // Measured 1.5e-6, the pairs split symmetrically about the single
    // wagon's frequency, and the same with pads and subgrade 10 × stiffer
    // again: not the track's coupling (that would fall as e^{-β x} with the
    // stiffness) but the rail modes' truncation, as in the time domain
    // above.
    assert!(worst < 5e-6, "{worst:e}: {fa:?} {fb:?}");
}

/// Example 2's scenario text with its `[wagon]` turned into the type
/// `freight` and `train` (TOML of `[[train]]` tables) appended.
fn as_train(train: &str) -> String {
    let src = std::fs::read_to_string(common::analysis("newton-clark-1979")).unwrap();
    let src = src.replace("[wagon]", "[vehicle_types.freight]");
    format!("{src}\n{train}")
}

/// A fresh temporary folder holding `text` as `train.toml`: the folder and
/// the file.
fn scenario_file(tag: &str, text: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let base = std::env::temp_dir().join(format!("trackdyn-train-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let scenario = base.join("train.toml");
    std::fs::write(&scenario, text).unwrap();
    (base, scenario)
}

/// Example 2's wagon (82 kN wheel loads) leading the same wagon at 40 kN.
fn loaded_and_lighter() -> String {
    as_train(
        "[[train]]\ntype = \"freight\"\nlength_m = 16.0\n\
         [[train]]\ntype = \"freight\"\nlength_m = 14.0\nset = { static_wheel_load_n = 40000.0 }\n",
    )
}

#[test]
fn a_one_vehicle_train_equals_the_wagon_scenario_bit_for_bit() {
    let set: Vec<String> = ["run.duration_s=0.1".to_string()].to_vec();
    let wagon = trackdyn::scenario::Scenario::load(&common::analysis("newton-clark-1979"), &set)
        .unwrap()
        .build()
        .unwrap()
        .run(&mut [])
        .unwrap();
    let text = as_train("[[train]]\ntype = \"freight\"\nlength_m = 16.0\n");
    let train = trackdyn::scenario::Scenario::from_toml_str(&text, &set, "train of one")
        .unwrap()
        .build()
        .unwrap()
        .run(&mut [])
        .unwrap();
    assert_eq!(wagon.history.names(), train.history.names());
    assert!(wagon
        .history
        .data
        .iter()
        .zip(train.history.data.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(
        serde_json::to_string(&wagon.summary).unwrap(),
        serde_json::to_string(&train.summary).unwrap()
    );
}

#[test]
fn a_consist_of_loaded_and_empty_wagons_has_each_vehicle_s_static_loads() {
    let text = loaded_and_lighter();
    let set = vec![
        "track.sleepers=140".to_string(),
        "run.duration_s=0.02".to_string(),
    ];
    let sim = trackdyn::scenario::Scenario::from_toml_str(&text, &set, "consist")
        .unwrap()
        .build()
        .unwrap();
    let v = &sim.system.vehicle;
    assert_eq!((v.n_wheels(), v.n_dofs()), (8, 20));
    // The rear (empty) vehicle's wheels first; the leading wheel last, 15 m
    // (half of each length) ahead of the empty body's centre.
    let loads = v.static_wheel_loads();
    for j in 0..4 {
        assert!((loads[j] - 40e3).abs() < 1e-6 * 40e3, "{loads:?}");
        assert!((loads[j + 4] - 82e3).abs() < 1e-6 * 82e3, "{loads:?}");
    }
    assert!((v.wheel_offsets[4] - v.wheel_offsets[0] - 15.0).abs() < 1e-12);
    assert_eq!(v.dof_names[0], "v2.body_bounce");
    assert_eq!(v.dof_names[10], "v1.body_bounce");
    // Errors name the field.
    for (bad, words) in [
        (
            "[[train]]\ntype = \"tanker\"\nlength_m = 16.0\n",
            "train[0].type",
        ),
        (
            "[[train]]\ntype = \"freight\"\nlength_m = 10.0\n",
            "train[0].length_m",
        ),
        (
            "[[train]]\ntype = \"freight\"\nlength_m = 16.0\nset = { body_mas_kg = 1.0 }\n",
            "train[0].set",
        ),
    ] {
        let e = trackdyn::scenario::Scenario::from_toml_str(&as_train(bad), &[], "bad")
            .and_then(|s| s.build().map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(e.contains(words), "{bad}: {e}");
    }
}

/// The named modes of a loaded and an empty wagon name each vehicle's own
/// (the lowest mode of a kind per set of vehicles): the body bounce of
/// each, at the frequency of that wagon alone on the same track (the
/// vehicles 15 m apart share only the track's quasi-static deflection at a
/// few Hz), the empty one's higher (its body 26 % of the loaded one's mass
/// on the same suspension).
#[test]
fn a_loaded_and_an_empty_wagon_each_have_their_named_body_modes() {
    let text = loaded_and_lighter();
    let set = vec!["track.sleepers=140".to_string()];
    let train = trackdyn::scenario::Scenario::from_toml_str(&text, &set, "consist")
        .unwrap()
        .build()
        .unwrap();
    let named = |sys: &trackdyn::model::system::System| {
        trackdyn::analysis::modes::ModalAnalysis::compute(sys, 20.0, false)
            .unwrap()
            .named()
    };
    let modes = named(&train.system);
    let find = |label: &str| {
        modes
            .iter()
            .find(|m| m.label == label)
            .unwrap_or_else(|| panic!("{label} not named: {modes:?}"))
            .frequency_hz
    };
    for (label, wheel_load) in [
        ("car body bounce (v1)", "82000"),
        ("car body bounce (v2)", "40000"),
        ("car body pitch (v1)", "82000"),
        ("car body pitch (v2)", "40000"),
    ] {
        let alone = common::load(
            "newton-clark-1979",
            &[
                "track.sleepers=140",
                &format!("wagon.static_wheel_load_n={wheel_load}"),
            ],
        )
        .build()
        .unwrap();
        let base = label.split(" (").next().unwrap();
        let f_alone = named(&alone.system)
            .iter()
            .find(|m| m.label == base)
            .unwrap()
            .frequency_hz;
        let f = find(label);
        eprintln!("{label}: {f:.4} Hz in the train, {f_alone:.4} Hz alone");
        assert!((f / f_alone - 1.0).abs() < 1e-3, "{label}: {f} {f_alone}");
    }
    assert!(find("car body bounce (v2)") > 1.5 * find("car body bounce (v1)"));
    // One of each vehicle kind per class of vehicles (here two), and no
    // label twice.
    for kind in [
        "car body bounce",
        "car body pitch",
        "bogie bounce",
        "bogie pitch",
    ] {
        let n = modes.iter().filter(|m| m.label.starts_with(kind)).count();
        assert_eq!(n, 2, "{kind}: {modes:?}");
    }
    for (k, m) in modes.iter().enumerate() {
        assert!(modes[..k].iter().all(|o| o.label != m.label), "{modes:?}");
    }
}

/// Zhai's wagon (Example 4's dipped joint) leading a second, identical
/// wagon whose body centre is 14 m behind (its leading wheel 2.1 m behind
/// the leading wagon's rear wheel) against the same wagon alone: the
/// leading vehicle's contact forces differ only by what reaches it through
/// the track from the trailing one. Measured through the joint and the P2
/// response: the largest difference is 0.23 % of the static load (the
/// nearest wheels' rail deflection basins overlap at their edges: a wheel
/// load's deflection 2.1 m away is a few per cent of its peak, and the
/// trailing wagon's own impact on the joint, 14 m later, has not yet
/// happened); the P1 and P2 of the leading wheel agree to 0.1 %.
#[test]
fn the_leading_vehicle_on_a_dipped_joint_runs_as_the_wagon_alone() {
    let sim = common::load(
        "zhai-1996",
        &[
            "track.sleepers=160",
            "output.record_every=1",
            "run.duration_s=0.08",
        ],
    )
    .build()
    .unwrap();
    let train = with_train(&sim, &[0.0, -14.0]);
    let (a, b) = (sim.run(&mut []).unwrap(), train.run(&mut []).unwrap());
    let p0 = a.summary.static_wheel_load_n[3];
    let mut worst = 0.0f64;
    for j in 1..=4 {
        let x = a.history.column(&format!("contact_force_n_w{j}")).unwrap();
        let y = b
            .history
            .column(&format!("contact_force_n_v1a{j}"))
            .unwrap();
        for (p, q) in x.iter().zip(&y) {
            worst = worst.max((p - q).abs() / p0);
        }
    }
    eprintln!("leading vehicle, train against alone: {worst:.2e} of P0");
    assert!(worst > 1e-6 && worst < 5e-3, "{worst:e}");
    // P1 and P2 of the leading wheel (the wagon's last, the train's v1a4).
    let lead = |o: &trackdyn::simulation::RunOutput, j: usize| {
        let i = &o.summary.impacts[j].impacts[0];
        (i.p1_n, i.p2_n)
    };
    let ((p1a, p2a), (p1b, p2b)) = (lead(&a, 3), lead(&b, 7));
    assert!((p1b / p1a - 1.0).abs() < 1e-3, "{p1a} {p1b}");
    assert!((p2b / p2a - 1.0).abs() < 1e-3, "{p2a} {p2b}");
    // The axle table names it and states that it leads.
    let row = &b.summary.axles[0];
    assert_eq!(
        (row.wheel.as_str(), row.vehicle, row.axle, row.leading),
        ("v1a4", 1, 4, true)
    );
    assert_eq!(row.p1_n, Some(p1b));
    assert_eq!(b.summary.axles.len(), 8);
    assert!(a.summary.axles.is_empty());
    // The console names the axles as the table does, leading first; one
    // vehicle keeps `wheel 1` (the rearmost) to `wheel 4`.
    let lines = trackdyn::report::run::wheel_lines(&b);
    let names: Vec<&str> = lines.iter().map(|l| l.split(':').next().unwrap()).collect();
    let table: Vec<String> = b.summary.axles.iter().map(|r| r.wheel.clone()).collect();
    assert_eq!(names[0], "v1a4 (leading)");
    assert_eq!(names[1..], table[1..]);
    assert!(lines[0].contains(&format!(
        "max {:.1} kN",
        b.summary.axles[0].max_contact_force_n / 1e3
    )));
    let alone = trackdyn::report::run::wheel_lines(&a);
    assert_eq!(alone[0].split(':').next(), Some("wheel 1"));
    assert_eq!(alone.len(), 4);
}

/// The sleeper-load recorder's forces are the channels' at every sleeper:
/// at the monitored sleeper its largest rail-seat and support forces are
/// the history's (the same samples: every `record_every`-th step), and
/// every sleeper an axle passed carries at least a share of the static
/// load (the rail seat of a sleeper under a wheel takes 30–60 % of it).
#[test]
fn sleeper_loads_are_the_channels_at_every_sleeper() {
    let sim = long_example2(&["run.duration_s=0.05", "output.record_every=4"]);
    let mut train = with_train(&sim, &[0.0, -15.0]);
    train.settings.sleeper_loads = Some(trackdyn::results::SleeperLoadSettings {
        every: 4,
        cycle_threshold_n: None,
    });
    let out = train.run(&mut []).unwrap();
    let l = out.summary.sleeper_loads.as_ref().unwrap();
    let m = out.summary.monitored_sleeper;
    let k = l.sleeper.iter().position(|&s| s == m).unwrap();
    let max = |name: &str| {
        out.history
            .column(name)
            .unwrap()
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (seat, support) = (max("pad_force_n"), max("sleeper_support_force_n"));
    assert!(
        (l.max_rail_seat_force_n[k] / seat - 1.0).abs() < 1e-9,
        "{} {seat}",
        l.max_rail_seat_force_n[k]
    );
    assert!(
        (l.max_support_force_n[k] / support - 1.0).abs() < 1e-9,
        "{} {support}",
        l.max_support_force_n[k]
    );
    let p0 = out.summary.static_wheel_load_n[0];
    let passed: Vec<usize> = (0..l.sleeper.len())
        .filter(|&k| l.axles_passed[k] > 0)
        .collect();
    assert!(!passed.is_empty());
    for &k in &passed {
        let f = l.max_rail_seat_force_n[k] / p0;
        assert!((0.3..1.0).contains(&f), "sleeper {}: {f}", l.sleeper[k]);
    }
    // The default threshold: 10 % of the mean static load.
    assert_eq!(l.cycle_threshold_n, 0.1 * p0);
}

/// A vertical coupler between a loaded and an empty wagon: the two bodies'
/// ends sit at different heights in statics, so the coupler carries a
/// force F and moves load from one vehicle to the other. Each vehicle is
/// in equilibrium as a whole, exactly (the model is linear in its
/// geometry): its wheels carry its weight plus F (the trailing vehicle,
/// F downward on its front end) or minus F (the leading one), and their
/// moment about its body centre is F's, F·L/2 (the weights of the
/// symmetric wagon have none).
#[test]
fn a_coupler_moves_load_between_vehicles_in_equilibrium() {
    let text = as_train(
        "[[train]]\ntype = \"freight\"\nlength_m = 16.0\n\
         [[train]]\ntype = \"freight\"\nlength_m = 14.0\nset = { static_wheel_load_n = 40000.0 }\n\
         coupler = { stiffness_n_per_m = 50e6, damping_n_s_per_m = 20e3 }\n",
    );
    let set = vec![
        "track.sleepers=140".to_string(),
        "run.duration_s=0.01".to_string(),
    ];
    let sim = trackdyn::scenario::Scenario::from_toml_str(&text, &set, "coupled")
        .unwrap()
        .build()
        .unwrap();
    let v = &sim.system.vehicle;
    let c = v
        .suspensions
        .iter()
        .find(|s| s.name == "coupler_2")
        .unwrap();
    assert_eq!((c.stiffness, c.damping), (25e6, 10e3)); // rail_share 0.5
    let st = static_equilibrium(&sim.system).unwrap();
    let nv = v.n_dofs();
    let f = c.force(&st.x[..nv], &vec![0.0; nv]);
    let p = &st.contact;
    // Weights: the load vector of each vehicle's DOFs (v2 first).
    let w2: f64 = v.load.rows(0, 10).sum();
    let w1: f64 = v.load.rows(10, 10).sum();
    let (c2, c1) = (
        v.wheel_offsets[..4].iter().sum::<f64>() / 4.0,
        v.wheel_offsets[4..].iter().sum::<f64>() / 4.0,
    );
    let sum = |r: std::ops::Range<usize>| -> f64 { p[r].iter().sum() };
    let moment = |r: std::ops::Range<usize>, centre: f64| -> f64 {
        r.map(|j| p[j] * (v.wheel_offsets[j] - centre)).sum()
    };
    eprintln!(
        "coupler force {f:.1} N; trailing {:.1} vs {:.1} N",
        sum(0..4),
        w2 + f
    );
    assert!(f.abs() > 500.0, "{f}");
    let tol = 1e-9 * (w1 + w2);
    assert!(
        (sum(0..4) - (w2 + f)).abs() < tol,
        "{} {}",
        sum(0..4),
        w2 + f
    );
    assert!(
        (sum(4..8) - (w1 - f)).abs() < tol,
        "{} {}",
        sum(4..8),
        w1 - f
    );
    assert!(
        (moment(0..4, c2) - f * 7.0).abs() < 1e-9 * w2 * 10.0,
        "{} {}",
        moment(0..4, c2),
        f * 7.0
    );
    assert!(
        (moment(4..8, c1) - f * 8.0).abs() < 1e-9 * w1 * 10.0,
        "{} {}",
        moment(4..8, c1),
        f * 8.0
    );
    // The run records it.
    let out = sim.run(&mut []).unwrap();
    assert!(out.history.column("coupler_2_force_n").is_some());
    // On the leading vehicle it is refused, naming the field.
    let bad = as_train(
        "[[train]]\ntype = \"freight\"\nlength_m = 16.0\ncoupler = { stiffness_n_per_m = 1e6 }\n",
    );
    let e = trackdyn::scenario::Scenario::from_toml_str(&bad, &set, "bad")
        .unwrap_err()
        .to_string();
    assert!(e.contains("train[0].coupler"), "{e}");
}

/// A train's spectral report with the prediction: every figure report.md
/// shows is written (the prediction figures of a train's wheels, named
/// `v1a4`, were left out while report.md linked them), and the compared
/// signals are the leading wheel's.
#[test]
fn a_train_s_spectral_report_writes_every_figure_it_shows() {
    let text = as_train(
        "[[train]]\ntype = \"freight\"\nlength_m = 16.0\n\
         [[train]]\ntype = \"freight\"\nlength_m = 16.0\nset = { static_wheel_load_n = 40000.0 }\n",
    )
    .replace("sleepers = 100 ", "window = true #")
    .replace("duration_s = 0.45 ", "distance_m = 30.0 #")
    .replace("record_every = 5", "record_every = 1")
    .replace(
        "kind = \"rail_indentation\"",
        "kind = \"roughness\"\nspectrum = \"fra4\"\nband_m = [1.5, 30.0]\nseed = 2",
    )
    .replace("length_m = 0.150\n", "")
    .replace("depth_m = 2.15e-3\n", "");
    let (base, scenario) = scenario_file("spectrum", &text);
    let out = base.join("spectrum");
    common::trackdyn(&[
        "spectrum",
        scenario.to_str().unwrap(),
        "--predict",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let links: Vec<&str> = report
        .split("](")
        .skip(1)
        .filter_map(|s| s.split_once(')').map(|(l, _)| l))
        .filter(|l| l.ends_with(".png"))
        .collect();
    assert!(
        links.contains(&"prediction_contact_force_v1a4.png"),
        "{links:?}"
    );
    // Four PSDs of the leading wheel, three of them compared.
    assert_eq!(links.len(), 7, "{links:?}");
    for l in &links {
        assert!(out.join(l).is_file(), "report.md shows {l}, not written");
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// A modes sweep of a train tracks each vehicle kind once per class of
/// vehicles: varying the second wagon's load moves its body modes
/// (`car_body_bounce_v2`) and leaves the leading wagon's
/// (`car_body_bounce_v1`); each equals that wagon alone on the same track
/// within 1e-3 (the track-mediated coupling). A sweep that named the
/// lowest mode of each kind followed one vehicle and lost the other.
#[test]
fn a_train_s_modes_sweep_tracks_each_vehicle_s_modes() {
    let text = loaded_and_lighter().replace("sleepers = 100 ", "sleepers = 140 #");
    let (base, scenario) = scenario_file("sweep", &text);
    let out = base.join("sweep");
    let loads = [30000.0, 40000.0, 60000.0];
    common::trackdyn(&[
        "sweep",
        scenario.to_str().unwrap(),
        "--analysis",
        "modes",
        "--vary",
        "train.1.set.static_wheel_load_n=30000,40000,60000",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    let mut rdr = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<Vec<String>> = rdr
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    let col = |name: &str| -> Vec<f64> {
        let k = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}: {header:?}"));
        rows.iter().map(|r| r[k].parse().unwrap()).collect()
    };
    assert!(
        !header.contains(&"car_body_bounce_hz".to_string()),
        "{header:?}"
    );
    for fam in ["car_body_pitch", "bogie_bounce", "bogie_pitch", "p2"] {
        assert!(
            header.contains(&format!("{fam}_v1_hz")),
            "{fam}: {header:?}"
        );
        assert!(
            header.contains(&format!("{fam}_v2_hz")),
            "{fam}: {header:?}"
        );
    }
    assert!(header.contains(&"rail_on_pads_hz".to_string()));
    let alone = |load: f64, label: &str| {
        let sim = common::load(
            "newton-clark-1979",
            &[
                "track.sleepers=140",
                &format!("wagon.static_wheel_load_n={load}"),
            ],
        )
        .build()
        .unwrap();
        trackdyn::analysis::modes::ModalAnalysis::compute(&sim.system, 20.0, false)
            .unwrap()
            .named()
            .iter()
            .find(|m| m.label == label)
            .unwrap()
            .frequency_hz
    };
    for (name, label) in [
        ("car_body_bounce", "car body bounce"),
        ("car_body_pitch", "car body pitch"),
    ] {
        let (v1, v2) = (col(&format!("{name}_v1_hz")), col(&format!("{name}_v2_hz")));
        let lead = alone(82000.0, label);
        for (k, &load) in loads.iter().enumerate() {
            let second = alone(load, label);
            eprintln!(
                "{label} at {load} N: v1 {:.4} (alone {lead:.4}), v2 {:.4} (alone {second:.4}) Hz",
                v1[k], v2[k]
            );
            assert!(
                (v1[k] / lead - 1.0).abs() < 1e-3,
                "{name} v1: {v1:?} {lead}"
            );
            assert!(
                (v2[k] / second - 1.0).abs() < 1e-3,
                "{name} v2: {v2:?} {second}"
            );
        }
        assert!(
            v2[0] > v2[1] && v2[1] > v2[2],
            "{name}: heavier is lower: {v2:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// A train's coupled receptance is at its leading wheel by name
/// (`wheel_v1a4`, as the history's columns), not by its internal number.
#[test]
fn a_train_s_receptance_names_the_leading_wheel() {
    let text = loaded_and_lighter();
    let sim = trackdyn::scenario::Scenario::from_toml_str(&text, &[], "consist")
        .unwrap()
        .build()
        .unwrap();
    let r =
        trackdyn::analysis::receptance::ReceptanceAnalysis::compute(&sim.system, (1.0, 100.0, 50))
            .unwrap();
    let names: Vec<&str> = r.series.iter().map(|s| s.0.as_str()).collect();
    assert_eq!(
        &names[3..],
        ["wheel_v1a4", "rail_under_wheel_v1a4"],
        "{names:?}"
    );
}

/// Messages name a train's wheels as the outputs do ("wheel v1a4"), one
/// vehicle's by number ("wheel 4").
#[test]
fn messages_name_a_train_s_wheels_as_the_outputs() {
    let sim = long_example2(&[]);
    assert_eq!(sim.system.vehicle.wheel_name(3), "4");
    let t = with_train(&sim, &[0.0, 20.0]);
    let v = &t.system.vehicle;
    let lead = v.wheel_dofs.len() - 1;
    assert_eq!(v.wheel_name(lead), v.wheel_label(lead));
    assert_eq!(v.wheel_name(lead), "v1a4");
}
