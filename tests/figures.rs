//! The figure check: every chart kind rendered in every preset, and every
//! SVG in `figures/`, has nothing drawn outside its frame, no data under a
//! legend and no overlapping text.
mod common;

use trackdyn::plot::check::check_svg;
use trackdyn::plot::{figure_svg, Chart, Figure, FigureStyle, Preset};

fn sine(n: usize, f: f64, a: f64) -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let y = t
        .iter()
        .map(|t| a * (2.0 * std::f64::consts::PI * f * t).sin())
        .collect();
    (t, y)
}

/// The chart kinds the reports draw.
fn kinds() -> Vec<(&'static str, Figure)> {
    let (t, y) = sine(2000, 3.0, 1.0);
    let (_, z) = sine(2000, 7.0, 0.4);
    // A zig-zag: the sharp corners that drew spikes.
    let zig: Vec<f64> = (0..2000)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let lines = Chart::new(
        "A long title of a chart with four lines that has to wrap or shrink to fit the column",
        "Time (s)",
        "Contact force factor P/P₀ (-)",
    )
    .with("wheel 1 (leading)", &t, &y)
    .with("wheel 2", &t, &z)
    .with("wheel 3", &t, &zig)
    .with(
        "wheel 4",
        &t,
        &y.iter().map(|v| 0.5 * v).collect::<Vec<_>>(),
    )
    .annotate(0.08, 1.0, "peak 1.00 at 0.083 s")
    .annotate(0.08, 1.0, "a second label at the same point")
    .band(0.5, 0.7, "contact loss 0.2 s");
    let f: Vec<f64> = (1..2000).map(|i| i as f64).collect();
    let psd: Vec<f64> = f
        .iter()
        .map(|f| 1e-8 / (1.0 + (f / 50.0).powi(2)))
        .collect();
    let log = Chart::new("PSD", "Frequency (Hz)", "PSD (N²/Hz)")
        .with("contact force", &f, &psd)
        .with(
            "prediction",
            &f,
            &psd.iter().map(|v| 2.0 * v).collect::<Vec<_>>(),
        )
        .log(true, true)
        .annotate(50.0, 1e-8, "52.0 Hz V/d");
    let mut phase: Vec<f64> = f.iter().map(|f| -(f * 0.3) % 180.0 - 1.0).collect();
    phase[500] = f64::NAN;
    let semilog = Chart::new("Phase", "Frequency (Hz)", "Phase (°)")
        .with("mid-span", &f, &phase)
        .log(true, false)
        .hline(-90.0, "−90°");
    let pts = Chart::new("Mode frequencies", "Mode", "Frequency (Hz)")
        .with_points("modes", &[1.0, 2.0, 3.0, 4.0], &[1.2, 5.0, 80.0, 610.0])
        .annotate(4.0, 610.0, "pinned-pinned 610 Hz")
        .annotate(3.0, 80.0, "P2 80 Hz")
        .annotate(2.0, 5.0, "bogie bounce")
        .annotate(1.0, 1.2, "body bounce")
        .y_band(500.0, 700.0, "80 % band");
    let tiny = Chart::new("Small values", "Time (s)", "Displacement (m)").with(
        "rail",
        &t,
        &y.iter().map(|v| 2e-8 * v).collect::<Vec<_>>(),
    );
    let panels = Figure::new(
        "Displacements at the contact point",
        vec![
            Chart::new("", "Time (s)", "Displacement (mm)")
                .with("wheel", &t, &y)
                .with("rail", &t, &z),
            Chart::new("", "Time (s)", "Irregularity (mm)").with("irregularity", &t, &zig),
        ],
    );
    let one = |c: Chart| Figure::new(&c.title.clone(), vec![c]);
    vec![
        ("lines", one(lines)),
        ("loglog", one(log)),
        ("semilog", one(semilog)),
        ("points", one(pts)),
        ("tiny", one(tiny)),
        ("panels", panels),
    ]
}

#[test]
fn every_chart_kind_passes_in_every_preset() {
    // The SVG check on every kind, preset and title setting, and the PNG
    // written and checked at its edges too: the slide preset and
    // `--no-titles` once put ink within 0.3 mm of the canvas's edge, which
    // only the PNG check sees.
    let keep = std::env::var("TRACKDYN_KEEP_FIGURES").ok();
    let base = keep
        .clone()
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("trackdyn-kinds-{}", std::process::id()))
        });
    let mut failures = Vec::new();
    for preset in [Preset::Single, Preset::Double, Preset::Slide] {
        for titles in [true, false] {
            let st = FigureStyle {
                titles,
                ..FigureStyle::preset(preset)
            };
            let dir = base.join(format!("{preset:?}-{titles}"));
            let mut out =
                trackdyn::plot::Styled::new(trackdyn::output::OutputDir::create(&dir).unwrap(), st);
            for (name, fig) in kinds() {
                let svg = figure_svg(&fig, &st).unwrap();
                for d in check_svg(&svg) {
                    failures.push(format!("{name} ({preset:?}, titles {titles}): {d}"));
                }
                trackdyn::plot::render_figure(&fig, name, &mut out).unwrap();
            }
            out.files.publish().unwrap();
            let (files, defects) = trackdyn::plot::check::check_dir(&dir).unwrap();
            assert_eq!(files, 2 * kinds().len());
            for (f, d) in defects {
                failures.push(format!(
                    "{} ({preset:?}, titles {titles}): {d}",
                    f.display()
                ));
            }
        }
    }
    if keep.is_none() {
        let _ = std::fs::remove_dir_all(&base);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every SVG and PNG in `figures/` (as committed: `trackdyn figures`
/// writes them) passes the check, the PNGs' edges included.
#[test]
fn every_committed_figure_passes() {
    // TRACKDYN_FIGURES_DIR checks another folder (e.g. a fresh `trackdyn
    // figures --out`).
    let root = std::env::var("TRACKDYN_FIGURES_DIR").map_or_else(
        |_| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("figures"),
        std::path::PathBuf::from,
    );
    let (n, defects) = trackdyn::plot::check::check_dir(&root).unwrap();
    let failures: Vec<String> = defects
        .iter()
        .map(|(p, d)| format!("{}: {d}", p.strip_prefix(&root).unwrap().display()))
        .collect();
    assert!(n > 50, "only {n} figures found");
    assert!(
        failures.is_empty(),
        "{} defects:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The impact charts show the first impact (Example 3: the flat's first
/// strike, whose peak is 1.533 × static (the paper: about 1.5), not the larger one
/// of the second revolution), over `output.impact_window_s`.
#[test]
fn the_impact_window_follows_the_first_impact() {
    let out = common::run("fermer-nielsen-1995", &[]);
    let first = out.summary.impacts[3].impacts[0].impact_s;
    for (window, [before, after]) in [
        (None, [0.012, 0.038]),
        (Some([0.002, 0.005]), [0.002, 0.005]),
    ] {
        let charts = trackdyn::report::run::charts(&out, window);
        let (_, fig) = charts
            .iter()
            .find(|(n, _)| *n == "contact_force_impact")
            .unwrap();
        let s = &fig.panels[0].series[0];
        let dt = out.history.sample_interval_s;
        assert!(
            (s.x[0] - (first - before)).abs() <= dt,
            "{} vs {}",
            s.x[0],
            first - before
        );
        assert!((s.x[s.x.len() - 1] - (first + after)).abs() <= dt);
        let peak = s.y.iter().cloned().fold(f64::MIN, f64::max);
        assert!((peak - 1.533).abs() < 0.0015, "{peak}");
    }
    let e = common::load_err("fermer-nielsen-1995", &["output.impact_window_s=[0.01, 0]"]);
    assert!(
        e.contains("output.impact_window_s") && e.contains("after > 0"),
        "{e}"
    );
}

/// The impact chart's peak label is the peak taken at every step, as in
/// `summary.json` and `impacts.csv` (Example 2: P1 356.3 kN on 82.0 kN,
/// 4.345 × static), not the largest of every `record_every`-th sample
/// (4.317), which the drawn line shows.
#[test]
fn the_impact_peak_label_is_taken_at_every_step() {
    let out = common::run("newton-clark-1979", &[]);
    let i = &out.summary.impacts[3].impacts[0];
    let p0 = out.summary.static_wheel_load_n[3];
    let charts = trackdyn::report::run::charts(&out, None);
    let (_, fig) = charts
        .iter()
        .find(|(n, _)| *n == "contact_force_impact")
        .unwrap();
    let c = &fig.panels[0];
    let sampled = c.series[0].y.iter().cloned().fold(f64::MIN, f64::max);
    let (x, y, text) = &c.annotations[0];
    assert!((y - i.p1_n / p0).abs() < 1e-12, "{y} vs {}", i.p1_n / p0);
    assert!((x - (i.impact_s + i.p1_after_s)).abs() < 1e-12);
    assert!((y - 4.345).abs() < 0.001, "{y}");
    assert!(*y > sampled + 0.01, "{y} vs the samples' {sampled}");
    assert_eq!(text, &format!("peak {y:.3} at {x:.4} s"));
}

/// `trackdyn check-figures` on a folder: clean figures pass (exit 0); a
/// figure with ink at its edge (a PNG whose first column is painted) is
/// named with the defect and the command fails.
#[test]
fn check_figures_names_the_defect_and_fails() {
    let dir = std::env::temp_dir().join(format!("trackdyn-checkfig-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("figures/zhai-1996");
    for f in ["contact_force.png", "contact_force.svg"] {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    let run = || {
        std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
            .args(["check-figures", dir.to_str().unwrap()])
            .output()
            .unwrap()
    };
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("2 figure files"));
    let mut img = image::open(dir.join("contact_force.png"))
        .unwrap()
        .to_rgb8();
    for y in 40..img.height() - 40 {
        img.put_pixel(0, y, image::Rgb([0, 0, 0]));
    }
    img.save(dir.join("contact_force.png")).unwrap();
    let o = run();
    assert!(!o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("contact_force.png: ink at the canvas's left edge"),
        "{out}"
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("1 defect in 2 figure files"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run's own figures in the slide preset and without titles: the top
/// tick label of the impact chart once reached the canvas's top edge
/// without a title, and the slide preset's title and y label its top and
/// left edges (ink within 0.3 mm, seen only in the PNGs).
#[test]
fn a_runs_figures_pass_in_the_slide_preset_and_without_titles() {
    let base = std::env::temp_dir().join(format!("trackdyn-presets-{}", std::process::id()));
    for (preset, titles) in [
        ("slide", true),
        ("slide", false),
        ("double", false),
        ("single", false),
    ] {
        let out = base.join(format!("{preset}-{titles}"));
        let mut args = vec![
            "run",
            "analyses/zhai-1996.toml",
            "--quiet",
            "--figure",
            preset,
            "--out",
        ];
        args.push(out.to_str().unwrap());
        if !titles {
            args.push("--no-titles");
        }
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_trackdyn"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (files, defects) = trackdyn::plot::check::check_dir(&out).unwrap();
        assert!(files >= 10, "{files}");
        assert!(defects.is_empty(), "{preset}, titles {titles}: {defects:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("warning: figure"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&base);
}
