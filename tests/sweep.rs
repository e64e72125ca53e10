//! Parameter sweeps: the grid, each point equal to a single run or modes
//! analysis, the speed rule, and the physics a sweep shows.
mod common;

use trackdyn::batch::{run_row, Analysis, Sweep, Vary};
use trackdyn::model::rail::pinned_pinned_frequency_hz;

fn sweep(vary: &[&str], analysis: Analysis, set: &[&str]) -> Sweep {
    Sweep {
        vary: vary.iter().map(|v| Vary::parse(v).unwrap()).collect(),
        analysis,
        set: set.iter().map(|s| s.to_string()).collect(),
    }
}

#[test]
fn ranges_lists_and_bad_specs() {
    assert_eq!(
        Vary::parse("run.speed_kmh=20:50:10").unwrap().values,
        vec![20.0, 30.0, 40.0, 50.0]
    );
    assert_eq!(
        Vary::parse("pad.stiffness_n_per_m=1e8, 2e8")
            .unwrap()
            .values,
        vec![1e8, 2e8]
    );
    for bad in [
        "speed", "=1,2", "a=1:2", "a=2:1:1", "a=1:2:0", "a=1,x", "a=nan",
    ] {
        let e = Vary::parse(bad).unwrap_err().to_string();
        assert!(e.contains("--vary") && e.contains(bad), "{bad}: {e}");
    }
}

/// A 2 × 2 grid is complete and in order (the last key fastest); every
/// point equals a single run of the scenario with the same `--set`
/// values, to the last bit.
#[test]
fn every_point_equals_a_single_run() {
    let path = common::analysis("zhai-1996");
    let s = sweep(
        &[
            "pad.stiffness_n_per_m=100e6,200e6",
            "sleeper.mass_kg=200,250",
        ],
        Analysis::Run,
        &["run.duration_s=0.08"],
    );
    let pts = s.points().unwrap();
    assert_eq!(
        pts,
        vec![
            vec![100e6, 200.0],
            vec![100e6, 250.0],
            vec![200e6, 200.0],
            vec![200e6, 250.0]
        ]
    );
    let res = s.run(&path, &|| {}).unwrap();
    assert_eq!(res.len(), 4);
    for (p, r) in pts.iter().zip(&res) {
        assert_eq!(&r.values, p);
        let single = common::run(
            "zhai-1996",
            &[
                "run.duration_s=0.08",
                &format!("pad.stiffness_n_per_m={:?}", p[0]),
                &format!("sleeper.mass_kg={:?}", p[1]),
            ],
        );
        assert_eq!(r.run.as_ref().unwrap(), &run_row(&single));
    }
}

/// Example 2 fixes `duration_s = 0.45` for 117 km/h: run at 60 km/h with
/// that duration, the rear bogie never reaches the indentation. A speed
/// sweep drops the fixed duration, and every wheel meets the defect.
#[test]
fn a_speed_sweep_lets_every_wheel_pass_every_defect() {
    let plain = common::run("newton-clark-1979", &["run.speed_kmh=60"]);
    let short = plain
        .summary
        .impacts
        .iter()
        .filter(|w| !w.impacts.iter().any(|i| i.cause == "excitation 1"))
        .count();
    assert!(short >= 2, "{short} wheels without the defect");
    let s = sweep(&["run.speed_kmh=60"], Analysis::Run, &[]);
    let sim = s
        .scenario(&common::analysis("newton-clark-1979"), &[60.0])
        .unwrap()
        .build()
        .unwrap();
    let out = sim.run(&mut []).unwrap();
    for w in &out.summary.impacts {
        assert!(
            w.impacts.iter().any(|i| i.cause == "excitation 1"),
            "wheel {} misses the defect",
            w.wheel
        );
    }
}

/// A modes sweep point's tracked P2 is `modes`' P2 of the same scenario;
/// the P2 mode stiffens with the pads; the pinned-pinned frequency falls
/// with the sleeper spacing and equals the Timoshenko pinned-pinned formula
/// (nodes at the sleepers: the supports do not move) within 3 %.
#[test]
fn modes_sweeps_show_p2_and_pinned_pinned() {
    let path = common::analysis("zhai-1996");
    let s = sweep(
        &["pad.stiffness_n_per_m=50e6,100e6,200e6"],
        Analysis::Modes,
        &[],
    );
    let mut res = s.run(&path, &|| {}).unwrap();
    trackdyn::batch::tracked::track(&s.vary, &mut res);
    let family = |r: &trackdyn::batch::Point, f: &str| {
        r.modes
            .iter()
            .find(|m| m.family == f)
            .unwrap_or_else(|| panic!("{f} tracked at {:?}", r.values))
            .frequency_hz
    };
    let p2: Vec<f64> = res.iter().map(|r| family(r, "p2")).collect();
    eprintln!("P2 against pad stiffness 50, 100, 200 MN/m: {p2:?} Hz");
    assert!(p2.windows(2).all(|w| w[1] > w[0]));
    // The point's P2 is the modes analysis' P2 of the same scenario.
    let sc = common::load("zhai-1996", &["pad.stiffness_n_per_m=100e6"]);
    let modal = trackdyn::analysis::modes::ModalAnalysis::compute(
        &sc.build().unwrap().system,
        2000.0,
        false,
    )
    .unwrap();
    let named = modal
        .named()
        .into_iter()
        .find(|m| m.label.starts_with("P2"))
        .unwrap();
    assert_eq!(named.frequency_hz, family(&res[1], "p2"));
    // Pinned-pinned against spacing, on stiff pads.
    let s = sweep(
        &["track.sleeper_spacing_m=0.5,0.6,0.7"],
        Analysis::Modes,
        &["pad.stiffness_n_per_m=2e9"],
    );
    let mut res = s.run(&path, &|| {}).unwrap();
    trackdyn::batch::tracked::track(&s.vary, &mut res);
    let section = sc.model.rail.section();
    let mut last = f64::INFINITY;
    for r in &res {
        let f = family(r, "pinned_pinned");
        let formula = pinned_pinned_frequency_hz(section, r.values[0]);
        eprintln!(
            "spacing {} m: pinned-pinned {f:.1} Hz, Timoshenko formula {formula:.1} Hz ({:+.2} %)",
            r.values[0],
            100.0 * (f / formula - 1.0)
        );
        assert!(common::rel(f, formula) < 0.03);
        assert!(f < last);
        last = f;
    }
}

/// A receptance sweep point's refined peaks equal `receptance` of the same
/// scenario on its default grid; the rail-on-pads peak rises with pad
/// stiffness.
#[test]
fn receptance_sweeps_give_the_labelled_peaks() {
    let path = common::analysis("zhai-1996");
    let s = sweep(
        &["pad.stiffness_n_per_m=100e6,300e6"],
        Analysis::Receptance,
        &[],
    );
    let mut res = s.run(&path, &|| {}).unwrap();
    trackdyn::batch::tracked::track(&s.vary, &mut res);
    let sc = common::load("zhai-1996", &["pad.stiffness_n_per_m=100e6"]);
    let sys = sc.build().unwrap().system;
    let (f0, n) = trackdyn::batch::RECEPTANCE_GRID;
    let top = trackdyn::analysis::receptance::default_max_frequency_hz(&sys);
    let r =
        trackdyn::analysis::receptance::ReceptanceAnalysis::compute(&sys, (f0, top, n)).unwrap();
    let want: Vec<(String, String, f64)> = r
        .peaks
        .iter()
        .flat_map(|(resp, ps)| {
            ps.iter()
                .map(move |p| (resp.clone(), p.label.clone(), p.frequency_hz))
        })
        .collect();
    let got: Vec<(String, String, f64)> = res[0]
        .all_peaks
        .iter()
        .map(|p| (p.response.clone(), p.label.clone(), p.frequency_hz))
        .collect();
    assert_eq!(want, got);
    let pads = |k: usize| {
        res[k]
            .peaks
            .iter()
            .find(|p| p.response == "rail_midspan" && p.label == "rail_on_pads")
            .unwrap()
            .frequency_hz
    };
    eprintln!(
        "rail on pads at 100 and 300 MN/m: {:.1}, {:.1} Hz",
        pads(0),
        pads(1)
    );
    assert!(pads(1) > pads(0));
}

/// The natural-frequency study (Newton & Clark's track, pads
/// 50–500 MN/m): tracked by shape, P2 and pinned-pinned rise monotonically
/// with pad stiffness, and the pinned-pinned family approaches the
/// Timoshenko rigid-pin formula from below (the pads' flexibility lets the
/// sleepers move; stiff pads pin them) and ends within 0.1 % of it. Before
/// tracking, the lowest mode labelled pinned-pinned dipped (618.5 Hz at
/// 350 MN/m after 619.4 at 325) and a fallback label sat on a mode with
/// damping ratio 0.27. sweep.csv has the fixed columns of every family.
#[test]
fn a_pad_stiffness_study_tracks_p2_and_pinned_pinned() {
    let path = common::analysis("newton-clark-1979");
    let s = sweep(
        &["pad.stiffness_n_per_m=50e6:500e6:75e6"],
        Analysis::Modes,
        &[],
    );
    let mut res = s.run(&path, &|| {}).unwrap();
    let warnings = trackdyn::batch::tracked::track(&s.vary, &mut res);
    eprintln!("{warnings:#?}");
    let fam = |f: &str| -> Vec<f64> {
        res.iter()
            .map(|r| r.modes.iter().find(|m| m.family == f).unwrap().frequency_hz)
            .collect()
    };
    let (p2, pp) = (fam("p2"), fam("pinned_pinned"));
    eprintln!("P2 {p2:.2?}\npinned-pinned {pp:.2?}");
    assert!(p2.windows(2).all(|w| w[1] > w[0]), "P2 monotonic");
    assert!(
        pp.windows(2).all(|w| w[1] > w[0]),
        "pinned-pinned monotonic"
    );
    let sc = common::load("newton-clark-1979", &[]);
    let formula =
        pinned_pinned_frequency_hz(sc.model.rail.section(), sc.model.track.sleeper_spacing_m);
    let gap: Vec<f64> = pp.iter().map(|f| (f / formula - 1.0).abs()).collect();
    eprintln!("Timoshenko rigid pins {formula:.2} Hz, relative gaps {gap:.4?}");
    assert!(gap[0] > 5.0 * gap[gap.len() - 1]);
    assert!(gap[gap.len() - 1] < 1e-3);
    // Every tracked step is the same shape.
    for r in &res[1..] {
        for m in r
            .modes
            .iter()
            .filter(|m| m.family == "p2" || m.family == "pinned_pinned")
        {
            assert!(m.mac.unwrap() > 0.95, "{m:?}");
        }
    }
    // The columns are those of the families, whatever the points hold.
    let out = std::env::temp_dir().join(format!("trackdyn-track-{}", std::process::id()));
    let mut dir = trackdyn::plot::Styled::new(
        trackdyn::output::OutputDir::create(&out).unwrap(),
        trackdyn::plot::FigureStyle::default(),
    );
    trackdyn::report::sweep::write(&s, &res, "t", &[], &warnings, &mut dir).unwrap();
    let published = dir.files.publish().unwrap();
    let csv = std::fs::read_to_string(published.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let mut want = vec!["pad.stiffness_n_per_m".to_string()];
    for f in trackdyn::analysis::modes::tracking::FAMILIES {
        for c in ["hz", "damping_ratio", "mac", "criterion"] {
            want.push(format!("{}_{c}", f.name));
        }
    }
    assert_eq!(header, want);
    let (n, defects) = trackdyn::plot::check::check_dir(&published).unwrap();
    assert!(n == 2 && defects.is_empty(), "{n} figures: {defects:?}");
    let _ = std::fs::remove_dir_all(&published);
}

/// A receptance sweep over pads: fixed columns; the refined pinned-pinned
/// peak of the track's mid-span receptance equals the Timoshenko formula
/// within 0.05 % at every stiffness (an exact pinned-pinned mode does not
/// move the sleepers, so the pads do not change it; on the old 2000-point
/// grid it read 619.995 Hz at every point, the grid's 2.6 Hz step), resolved
/// to 1e-6 of its frequency; the coupled wheel receptance's P2 peak rises
/// with the tracked P2 mode, below it by the damping (within 2ζ).
#[test]
fn a_receptance_sweep_names_refined_peaks_per_family() {
    let path = common::analysis("newton-clark-1979");
    let s = sweep(
        &["pad.stiffness_n_per_m=50e6,500e6"],
        Analysis::Receptance,
        &[],
    );
    let mut res = s.run(&path, &|| {}).unwrap();
    trackdyn::batch::tracked::track(&s.vary, &mut res);
    let sc = common::load("newton-clark-1979", &[]);
    let formula =
        pinned_pinned_frequency_hz(sc.model.rail.section(), sc.model.track.sleeper_spacing_m);
    let mut p2 = Vec::new();
    for r in &res {
        let pk = |resp: &str, f: &str| {
            r.peaks
                .iter()
                .find(|p| p.response == resp && p.label == f)
                .unwrap_or_else(|| panic!("{resp} {f} at {:?}", r.values))
                .clone()
        };
        let pp = pk("rail_midspan", "pinned_pinned");
        eprintln!(
            "{:?}: mid-span pinned-pinned {:.3} Hz (formula {formula:.3})",
            r.values, pp.frequency_hz
        );
        assert!(common::rel(pp.frequency_hz, formula) < 5e-4);
        assert!(pp.resolution_hz <= 1e-6 * pp.frequency_hz * 1.01);
        let wheel = pk("wheel4", "p2");
        let mode = r.modes.iter().find(|m| m.family == "p2").unwrap();
        eprintln!(
            "  wheel P2 peak {:.3} Hz, mode {:.3} Hz (ζ {:.3})",
            wheel.frequency_hz, mode.frequency_hz, mode.damping_ratio
        );
        assert!(wheel.frequency_hz < mode.frequency_hz);
        assert!(1.0 - wheel.frequency_hz / mode.frequency_hz < 2.0 * mode.damping_ratio);
        p2.push((wheel.frequency_hz, mode.frequency_hz));
    }
    let (dpeak, dmode) = (p2[1].0 - p2[0].0, p2[1].1 - p2[0].1);
    assert!(
        (dpeak / dmode - 1.0).abs() < 0.05,
        "{dpeak} against {dmode}"
    );
    // A fixed set of columns.
    let out = std::env::temp_dir().join(format!("trackdyn-rtrack-{}", std::process::id()));
    let mut dir = trackdyn::plot::Styled::new(
        trackdyn::output::OutputDir::create(&out).unwrap(),
        trackdyn::plot::FigureStyle::default(),
    );
    trackdyn::report::sweep::write(&s, &res, "t", &[], &[], &mut dir).unwrap();
    let published = dir.files.publish().unwrap();
    let csv = std::fs::read_to_string(published.join("sweep.csv")).unwrap();
    let header = csv.lines().next().unwrap().split(',').count();
    // key + 7 modal frequencies + 2 track responses × 3 peaks × 2 + 2
    // coupled responses × 7 families × 2.
    assert_eq!(header, 1 + 7 + 12 + 28);
    assert!(published.join("sweep_receptance_wheel4.png").exists());
    // Every figure passes the figure check (heat maps, frequency panels).
    let (n, defects) = trackdyn::plot::check::check_dir(&published).unwrap();
    assert!(n >= 10 && defects.is_empty(), "{n} figures: {defects:?}");
    let _ = std::fs::remove_dir_all(&published);
}

/// Two keys give a heat map of the largest contact force with the curves.
#[test]
fn a_two_key_sweep_draws_a_heat_map() {
    let out = std::env::temp_dir().join(format!("trackdyn-heat-{}", std::process::id()));
    common::trackdyn(&[
        "sweep",
        common::analysis("zhai-1996").to_str().unwrap(),
        "--vary",
        "run.speed_kmh=40,80",
        "--vary",
        "pad.stiffness_n_per_m=100e6,200e6",
        "--set",
        "run.dt_s=4e-5",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    for f in [
        "sweep_heatmap.png",
        "sweep_heatmap.svg",
        "sweep_forces.png",
        "sweep.csv",
    ] {
        assert!(
            std::fs::metadata(out.join(f))
                .map(|m| m.len() > 0)
                .unwrap_or(false),
            "{f}"
        );
    }
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    let (n, defects) = trackdyn::plot::check::check_dir(&out).unwrap();
    assert!(n == 4 && defects.is_empty(), "{n} figures: {defects:?}");
    let _ = std::fs::remove_dir_all(&out);
}

/// A key varied twice, or sampled twice, is refused before any work (its
/// second values overrode the first at every point: identical rows under
/// two labels).
#[test]
fn a_key_varied_or_sampled_twice_is_refused() {
    let s = sweep(
        &["run.speed_kmh=40,50", "run.speed_kmh=60"],
        Analysis::Run,
        &[],
    );
    let e = s.points().unwrap_err().to_string();
    assert!(
        e.contains("--vary") && e.contains("run.speed_kmh") && e.contains("varied twice"),
        "{e}"
    );
    let mc = trackdyn::batch::MonteCarlo {
        runs: 2,
        seed: 1,
        set: Vec::new(),
        sample: [
            "pad.stiffness_n_per_m=lognormal:44e6:0.3",
            "pad.stiffness_n_per_m=normal:44e6:1e6",
        ]
        .iter()
        .map(|s| trackdyn::batch::Sample::parse(s).unwrap())
        .collect(),
    };
    let e = mc
        .scenario(&common::analysis("zhai-1996"), 0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("--sample") && e.contains("sampled twice"), "{e}");
}
