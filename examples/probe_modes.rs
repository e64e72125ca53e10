use std::time::Instant;
use trackdyn::analysis::modes::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sc = trackdyn::scenario::Scenario::load(
        std::path::Path::new(&args[1]),
        &args[2..]
            .iter()
            .filter(|a| *a != "shapes")
            .cloned()
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let m = sc.build().unwrap();
    let sys = &m.system;
    let t0 = Instant::now();
    let lin = sys.linearise(0.0);
    let t1 = Instant::now();
    let modes = undamped_modes(&lin).unwrap();
    let t2 = Instant::now();
    let info = describe(sys, &lin, &modes, 3000.0);
    let t3 = Instant::now();
    eprintln!(
        "n={} linearise {:?} eigen {:?} describe {:?}",
        lin.n_dofs(),
        t1 - t0,
        t2 - t1,
        t3 - t2
    );
    let mut last = String::new();
    for i in &info {
        if i.label != last || i.frequency_hz < 30.0 {
            println!(
                "{:4} {:9.3} Hz zeta {:.4} {:40} contact {:.3} node {:.3} kin {:?}",
                i.mode,
                i.frequency_hz,
                i.damping_ratio,
                i.label,
                i.contact_share,
                i.sleeper_node_ratio,
                i.kinetic
                    .iter()
                    .map(|v| (v * 100.0).round() / 100.0)
                    .collect::<Vec<_>>()
            );
        }
        last = i.label.clone();
    }
    if let Some(b) = contact_band(&info, 0.8) {
        println!("contact band {:?}", b);
    }
    let t4 = Instant::now();
    let roots = damped_roots(sys, &lin, args.iter().any(|a| a == "shapes")).unwrap_or_default();
    eprintln!("damped {:?} ({} roots)", t4.elapsed(), roots.len());
    for r in roots.iter().take(12) {
        println!(
            "{:9.3} Hz zeta {:.4} over {}",
            r.frequency_hz, r.damping_ratio, r.overdamped
        );
    }
}
