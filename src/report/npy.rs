//! An NPY (numpy format 1.0) file of `f64` rows written as they come, its
//! shape filled in when it is finished. Written here because ndarray-npy
//! writes whole arrays only, and a long run's history is never one in
//! memory: it is streamed, as `history.csv` is.
//!
//! Layout: the magic `\x93NUMPY`, version 1.0, a little-endian u16 header
//! length, the header dict padded with spaces to a 64-byte boundary and
//! ended by `\n`, then the values, C order, little-endian.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};

/// Bytes before the data: fixed, so that the header can be rewritten with
/// the final row count in place.
const PREAMBLE: usize = 128;

fn preamble(rows: usize, cols: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    npy_header(&dict, PREAMBLE)
}

/// Magic, version, header length and the header dict padded with spaces
/// and ended by `\n` to a multiple of 64 bytes, at least `at_least` long.
/// Version 1.0 holds a header of up to 65535 bytes, 2.0 a u32 length.
fn npy_header(dict: &str, at_least: usize) -> Vec<u8> {
    let v1 = dict.len() + 11 <= u16::MAX as usize;
    let fixed = if v1 { 10 } else { 12 };
    let total = ((fixed + dict.len() + 1).div_ceil(64) * 64).max(at_least);
    let hlen = total - fixed;
    let mut h = Vec::with_capacity(total);
    h.extend_from_slice(b"\x93NUMPY");
    if v1 {
        h.extend_from_slice(&[1, 0]);
        h.extend_from_slice(&(hlen as u16).to_le_bytes());
    } else {
        h.extend_from_slice(&[2, 0]);
        h.extend_from_slice(&(hlen as u32).to_le_bytes());
    }
    h.extend_from_slice(dict.as_bytes());
    h.resize(total - 1, b' ');
    h.push(b'\n');
    h
}

/// Rows of `cols` values streamed into an NPY file.
pub struct NpyRows {
    out: BufWriter<File>,
    cols: usize,
    rows: usize,
}

impl NpyRows {
    /// A writer of rows of `cols` float64 columns into `file`.
    pub fn create(file: File, cols: usize) -> std::io::Result<Self> {
        let mut out = BufWriter::with_capacity(1 << 20, file);
        out.write_all(&preamble(0, cols))?;
        Ok(NpyRows { out, cols, rows: 0 })
    }

    /// Append one row (`cols` values).
    pub fn push(&mut self, row: &[f64]) -> std::io::Result<()> {
        debug_assert_eq!(row.len(), self.cols);
        for v in row {
            self.out.write_all(&v.to_le_bytes())?;
        }
        self.rows += 1;
        Ok(())
    }

    /// Write the final shape into the header and flush.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.out.flush()?;
        let mut f = self.out.into_inner().map_err(|e| e.into_error())?;
        f.seek(SeekFrom::Start(0))?;
        let head = preamble(self.rows, self.cols);
        f.write_all(&head)?;
        f.flush()?;
        // The size on disk: what was meant, or the write was cut short.
        let expected = head.len() as u64 + 8 * (self.rows * self.cols) as u64;
        let len = f.metadata()?.len();
        if len != expected {
            return Err(std::io::Error::other(format!(
                "written short: {len} bytes on disk of {expected} (disk full or quota?)"
            )));
        }
        Ok(())
    }
}

/// The numpy type of a column of text cells: integers (`<i8`, or `<u8`
/// past `i64::MAX`, as seeds are) unless the column's name carries a unit
/// (a swept `run.speed_kmh` of 40, 60 is a quantity, not a count: `<f8`),
/// finite-or-empty numbers (`<f8`, empty cells NaN), `true`/`false`
/// (`|b1`), else text (`<U` as wide as the longest cell). A column of
/// empty cells is text; a table without rows has `<f8` columns.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Int,
    UInt,
    Float,
    Bool,
    Text(usize),
}

impl Kind {
    fn of(name: &str, cells: &[&str]) -> Kind {
        if cells.is_empty() {
            return Kind::Float;
        }
        let full: Vec<&str> = cells.iter().copied().filter(|c| !c.is_empty()).collect();
        let all = |f: &dyn Fn(&str) -> bool| !full.is_empty() && full.iter().all(|c| f(c));
        let complete = full.len() == cells.len();
        let count = crate::scenario::annotate::unit_of(name).is_none();
        if count && complete && all(&|c| c.parse::<i64>().is_ok()) {
            Kind::Int
        } else if count && complete && all(&|c| c.parse::<u64>().is_ok()) {
            Kind::UInt
        } else if all(&|c| c.parse::<f64>().is_ok_and(f64::is_finite)) {
            Kind::Float
        } else if complete && all(&|c| c == "true" || c == "false") {
            Kind::Bool
        } else {
            Kind::Text(
                cells
                    .iter()
                    .map(|c| c.chars().count())
                    .max()
                    .unwrap_or(0)
                    .max(1),
            )
        }
    }

    fn descr(self) -> String {
        match self {
            Kind::Int => "<i8".into(),
            Kind::UInt => "<u8".into(),
            Kind::Float => "<f8".into(),
            Kind::Bool => "|b1".into(),
            Kind::Text(n) => format!("<U{n}"),
        }
    }

    fn push(self, cell: &str, out: &mut Vec<u8>) {
        match self {
            Kind::Int => out.extend_from_slice(&cell.parse::<i64>().unwrap_or(0).to_le_bytes()),
            Kind::UInt => out.extend_from_slice(&cell.parse::<u64>().unwrap_or(0).to_le_bytes()),
            Kind::Float => {
                out.extend_from_slice(&cell.parse::<f64>().unwrap_or(f64::NAN).to_le_bytes())
            }
            Kind::Bool => out.push(u8::from(cell == "true")),
            Kind::Text(n) => {
                let mut k = 0;
                for ch in cell.chars().take(n) {
                    out.extend_from_slice(&(ch as u32).to_le_bytes());
                    k += 1;
                }
                out.resize(out.len() + 4 * (n - k), 0);
            }
        }
    }
}

/// A table of text cells (the rows of a CSV with text columns) as a numpy
/// structured array of shape `(rows,)`: one named field per column, typed
/// by the column kind rule, so that `np.load(f)["frequency_hz"]` is a float column
/// and `["label"]` a string column. The values are the CSV's (the same
/// digits). ndarray-npy writes plain arrays only, hence this writer.
pub fn record_table(header: &[&str], rows: &[Vec<String>]) -> Vec<u8> {
    let kinds: Vec<Kind> = (0..header.len())
        .map(|j| {
            let col: Vec<&str> = rows
                .iter()
                .map(|r| r.get(j).map_or("", |s| s.as_str()))
                .collect();
            Kind::of(header[j], &col)
        })
        .collect();
    let fields: Vec<String> = header
        .iter()
        .zip(&kinds)
        .map(|(h, k)| {
            format!(
                "('{}', '{}')",
                h.replace('\\', "\\\\").replace('\'', "\\'"),
                k.descr()
            )
        })
        .collect();
    let dict = format!(
        "{{'descr': [{}], 'fortran_order': False, 'shape': ({},), }}",
        fields.join(", "),
        rows.len()
    );
    let mut out = npy_header(&dict, 0);
    out.reserve(rows.len() * 8 * header.len());
    for r in rows {
        for (j, k) in kinds.iter().enumerate() {
            k.push(r.get(j).map_or("", |s| s.as_str()), &mut out);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against `numpy.save` (numpy 2.4.6) of the same table
    /// (`tests/fixtures/make_npy_records_fixture.py`): the same field
    /// names and types, and the data bytes identical.
    #[test]
    fn records_match_numpy() {
        let rows: Vec<Vec<String>> = [
            [
                "1",
                "0.5",
                "body bounce",
                "true",
                "18446744073709551615",
                "",
            ],
            ["2", "-1.25e-3", "P2 (wheelset)", "false", "7", "3.5"],
            ["3", "1e300", "π ≈ 3", "true", "0", "-2"],
        ]
        .iter()
        .map(|r| r.iter().map(|s| s.to_string()).collect())
        .collect();
        let header = ["mode", "frequency_hz", "label", "named", "seed", "ratio"];
        let ours = record_table(&header, &rows);
        let numpy = std::fs::read(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/fixtures/records_numpy.npy"
        ))
        .unwrap();
        let split = |b: &[u8]| {
            let h = u16::from_le_bytes([b[8], b[9]]) as usize;
            (
                String::from_utf8(b[10..10 + h].to_vec()).unwrap(),
                b[10 + h..].to_vec(),
            )
        };
        let (h_ours, d_ours) = split(&ours);
        let (h_np, d_np) = split(&numpy);
        assert_eq!((ours.len() - d_ours.len()) % 64, 0, "64-byte aligned");
        let descr = |h: &str| h[h.find('[').unwrap()..=h.find(']').unwrap()].to_string();
        assert_eq!(descr(&h_ours), descr(&h_np));
        assert!(h_ours.contains("'shape': (3,)") && h_np.contains("'shape': (3,)"));
        assert_eq!(d_ours, d_np);
        assert_eq!(Kind::of("label", &["", ""]), Kind::Text(1));
        assert_eq!(Kind::of("run.speed_kmh", &["40", "60"]), Kind::Float);
        assert_eq!(Kind::of("track.sleepers", &["40", "60"]), Kind::Int);
        assert_eq!(Kind::of("ratio", &[]), Kind::Float);
    }

    /// What ndarray-npy (an independent reader) reads back is what was
    /// written, in shape and in every bit.
    #[test]
    fn reads_back_with_ndarray_npy() {
        let p = std::env::temp_dir().join(format!("trackdyn-npy-{}.npy", std::process::id()));
        let mut w = NpyRows::create(File::create(&p).unwrap(), 3).unwrap();
        for i in 0..1000 {
            w.push(&[i as f64, (i as f64).sin(), -1e-300 * i as f64])
                .unwrap();
        }
        w.finish().unwrap();
        let a: ndarray::Array2<f64> = ndarray_npy::read_npy(&p).unwrap();
        assert_eq!(a.dim(), (1000, 3));
        for i in 0..1000 {
            assert_eq!(a[(i, 1)].to_bits(), (i as f64).sin().to_bits());
        }
        assert_eq!(preamble(123_456_789, 40).len(), PREAMBLE);
        let _ = std::fs::remove_file(&p);
    }
}
