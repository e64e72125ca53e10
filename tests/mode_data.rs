//! Mode shapes as data: `mode_shapes.npy` holds every DOF of every listed
//! mode (M-orthonormal: φᵀMφ = I), `dofs.csv` names each row, and
//! `damped_modes.csv` joins `modes.csv` by the nearest undamped mode.
mod common;

use ndarray::Array2;

#[test]
fn mode_shapes_npy_and_the_dof_map() {
    let out = common::cli_into(
        "modes",
        "zhai-1996",
        &["--max-frequency-hz", "300"],
        "modedata",
    );
    let phi: Array2<f64> = ndarray_npy::read_npy(out.join("mode_shapes.npy")).unwrap();
    let sim = common::load("zhai-1996", &[]).build().unwrap();
    let n = sim.system.n_dofs();
    let modes = std::fs::read_to_string(out.join("modes.csv")).unwrap();
    let listed = modes.lines().count() - 1;
    assert_eq!(phi.dim(), (n, listed));
    // φᵀ M φ = I on the first modes, with the model's own (diagonal) mass
    // matrix.
    let m = sim.system.linearise(0.0).mass;
    for a in 0..listed.min(5) {
        for b in 0..listed.min(5) {
            let s: f64 = (0..n).map(|i| phi[(i, a)] * m[i] * phi[(i, b)]).sum();
            let want = if a == b { 1.0 } else { 0.0 };
            assert!((s - want).abs() < 1e-8, "({a}, {b}): {s}");
        }
    }
    let dofs = std::fs::read_to_string(out.join("dofs.csv")).unwrap();
    let rows: Vec<&str> = dofs.lines().skip(1).collect();
    assert_eq!(rows.len(), n);
    for (k, r) in rows.iter().enumerate() {
        assert!(r.starts_with(&format!("{k},")), "row {k}: {r}");
    }
    assert!(rows[0].contains("vehicle"));
    assert!(rows.iter().any(|r| r.contains("rail_deflection_mode,1,")));
    assert!(rows.iter().any(|r| r.contains("sleeper,sleeper 1,")));
    let rail: Array2<f64> = ndarray_npy::read_npy(out.join("mode_shapes_rail.npy")).unwrap();
    assert_eq!(rail.dim(), (sim.system.track.n_sleepers(), listed));
    // Every damped root names an undamped mode that exists.
    let damped = std::fs::read_to_string(out.join("damped_modes.csv")).unwrap();
    let header: Vec<&str> = damped.lines().next().unwrap().split(',').collect();
    let c = header
        .iter()
        .position(|h| *h == "nearest_undamped_mode")
        .unwrap();
    for line in damped.lines().skip(1) {
        let k: usize = line.split(',').nth(c).unwrap().parse().unwrap();
        assert!((1..=listed).contains(&k));
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `history.npy` holds `history.csv`'s values at full precision, in its
/// column order: equal to the CSV's 10 significant digits.
#[test]
fn history_npy_equals_history_csv() {
    let out = common::cli_into(
        "run",
        "newton-clark-1979",
        &["--set", "run.duration_s=0.02"],
        "histnpy",
    );
    npy_matches_csv(&out, "history");
    let _ = std::fs::remove_dir_all(&out);
}

/// `<stem>.npy` in `dir` equals `<stem>.csv` to the CSV's precision, in
/// shape and column order.
fn npy_matches_csv(dir: &std::path::Path, stem: &str) {
    let a: Array2<f64> = ndarray_npy::read_npy(dir.join(format!("{stem}.npy"))).unwrap();
    let csv = std::fs::read_to_string(dir.join(format!("{stem}.csv"))).unwrap();
    let mut lines = csv.lines();
    let cols = lines.next().unwrap().split(',').count();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(a.dim(), (rows.len(), cols), "{stem}");
    for (i, r) in rows.iter().enumerate() {
        for (j, v) in r.iter().enumerate() {
            assert!(
                (a[(i, j)] - v).abs() <= 1e-9 * v.abs().max(1e-30),
                "{stem} ({i}, {j}): {} vs {v}",
                a[(i, j)]
            );
        }
    }
}

/// A numeric table has its NPY twin (`Tables::write_table`, as spectrum,
/// bands, prediction and profile): receptance here.
#[test]
fn tables_have_npy_twins() {
    let out = common::cli_into("receptance", "dong-1994", &["--points", "200"], "recnpy");
    npy_matches_csv(&out, "receptance");
    let _ = std::fs::remove_dir_all(&out);
}

/// A structured NPY read by hand (format 1.0): field names and types from
/// the header, then each record's cells as text, to compare with the CSV.
fn read_records(bytes: &[u8]) -> (Vec<(String, String)>, Vec<Vec<String>>) {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let h = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + h]).unwrap();
    let descr = &header[header.find('[').unwrap() + 1..header.find(']').unwrap()];
    let fields: Vec<(String, String)> = descr
        .split("), (")
        .map(|f| {
            let parts: Vec<&str> = f
                .trim_matches(|c| c == '(' || c == ')')
                .split("', '")
                .collect();
            (
                parts[0].trim_matches('\'').to_string(),
                parts[1].trim_matches('\'').to_string(),
            )
        })
        .collect();
    let width = |t: &str| match t {
        "<i8" | "<u8" | "<f8" => 8,
        "|b1" => 1,
        u => 4 * u[2..].parse::<usize>().unwrap(),
    };
    let size: usize = fields.iter().map(|(_, t)| width(t)).sum();
    let data = &bytes[10 + h..];
    assert_eq!(data.len() % size, 0);
    let rows = data
        .chunks(size)
        .map(|rec| {
            let mut at = 0;
            fields
                .iter()
                .map(|(_, t)| {
                    let b = &rec[at..at + width(t)];
                    at += width(t);
                    let w8 = || <[u8; 8]>::try_from(b).unwrap();
                    match t.as_str() {
                        "<i8" => i64::from_le_bytes(w8()).to_string(),
                        "<u8" => u64::from_le_bytes(w8()).to_string(),
                        "<f8" => format!("{:e}", f64::from_le_bytes(w8())),
                        "|b1" => (b[0] == 1).to_string(),
                        _ => b
                            .chunks(4)
                            .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
                            .take_while(|&c| c != 0)
                            .map(|c| char::from_u32(c).unwrap())
                            .collect(),
                    }
                })
                .collect()
        })
        .collect();
    (fields, rows)
}

/// The tables with text columns (`modes`, `damped_modes`, `dofs`) are
/// numpy structured arrays beside their CSVs: one field per CSV column,
/// named as in the header, typed (mode numbers integers, frequencies
/// floats, labels strings, the overdamped flag boolean), every cell equal.
#[test]
fn text_tables_are_structured_npy_equal_to_the_csv() {
    let out = common::cli_into(
        "modes",
        "newton-clark-1979",
        &["--max-frequency-hz", "700"],
        "records",
    );
    for (stem, typed) in [
        (
            "modes",
            &[("mode", "<i8"), ("frequency_hz", "<f8"), ("label", "<U")][..],
        ),
        (
            "damped_modes",
            &[("overdamped", "|b1"), ("nearest_undamped_mode", "<i8")][..],
        ),
        (
            "dofs",
            &[("dof", "<i8"), ("kind", "<U"), ("position_m", "<f8")][..],
        ),
    ] {
        let (fields, rows) = read_records(&std::fs::read(out.join(format!("{stem}.npy"))).unwrap());
        let mut csv = csv::Reader::from_path(out.join(format!("{stem}.csv"))).unwrap();
        let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
        let names: Vec<String> = fields.iter().map(|(n, _)| n.clone()).collect();
        assert_eq!(names, header, "{stem}");
        for (name, t) in typed {
            let (_, got) = fields.iter().find(|(n, _)| n == name).unwrap();
            assert!(got.starts_with(t), "{stem}.{name}: {got}");
        }
        let body: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
        assert_eq!(rows.len(), body.len(), "{stem}");
        for (r, rec) in rows.iter().zip(&body) {
            for ((cell, csv_cell), (name, t)) in r.iter().zip(rec.iter()).zip(&fields) {
                let same = match t.as_str() {
                    "<f8" if csv_cell.is_empty() => cell == "NaN",
                    "<f8" => cell.parse::<f64>().unwrap() == csv_cell.parse::<f64>().unwrap(),
                    _ => cell == csv_cell,
                };
                assert!(same, "{stem}.{name}: {cell} vs {csv_cell}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}
