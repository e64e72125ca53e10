use std::time::Instant;
use trackdyn::analysis::receptance::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sc =
        trackdyn::scenario::Scenario::load(std::path::Path::new(&args[1]), &args[2..]).unwrap();
    let m = sc.build().unwrap();
    let t = &m.system.track;
    let d = t.sleeper_positions[1] - t.sleeper_positions[0];
    let mid = t.rail.length / 2.0;
    let pts = vec![
        TrackPoint {
            name: "mid".into(),
            force_at: mid,
            response: Response::Rail(mid),
        },
        TrackPoint {
            name: "above".into(),
            force_at: mid + d / 2.0,
            response: Response::Rail(mid + d / 2.0),
        },
        TrackPoint {
            name: "sleeper".into(),
            force_at: mid + d / 2.0,
            response: Response::Sleeper(t.n_sleepers() / 2),
        },
    ];
    let f = log_grid(1.0, 5000.0, 2000);
    let t0 = Instant::now();
    let h = track_receptance(t, &pts, &f);
    eprintln!("track FRF {:?}", t0.elapsed());
    for k in (0..2000).step_by(100) {
        println!(
            "{:8.1} {:.3e} {:.3e} {:.3e}",
            f[k],
            h[0][k].norm(),
            h[1][k].norm(),
            h[2][k].norm()
        );
    }
    println!("static check: 1/|H(1Hz)| mid {:.4e}", 1.0 / h[0][0].norm());
    for (k, fk) in peaks(&f, &h[0], 1.05) {
        println!("mid peak {:.1} Hz {:.3e}", fk, h[0][k].norm());
    }
    for (k, fk) in peaks(&f, &h[1], 1.05) {
        println!("above peak {:.1} Hz {:.3e}", fk, h[1][k].norm());
    }
    let lin = m.system.linearise(0.0);
    let t1 = Instant::now();
    let (w, r) = coupled_receptance(&m.system, &lin, 3, &f);
    eprintln!("coupled FRF {:?}", t1.elapsed());
    for (k, fk) in peaks(&f, &w, 1.05) {
        println!("wheel peak {:.1} Hz {:.3e}", fk, w[k].norm());
    }
    let _ = r;
}
