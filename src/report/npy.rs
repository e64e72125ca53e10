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
    let mut h = Vec::with_capacity(PREAMBLE);
    h.extend_from_slice(b"\x93NUMPY\x01\x00");
    h.extend_from_slice(&((PREAMBLE - 10) as u16).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h.resize(PREAMBLE - 1, b' ');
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
        f.write_all(&preamble(self.rows, self.cols))?;
        f.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
