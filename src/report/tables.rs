//! Table writers: a numeric table as CSV and NPY twins, a table with text
//! columns as CSV and a numpy structured array, and the CSV and NPY bytes
//! themselves. Every file goes through [`Files::write`] (whole, its size
//! checked); [`Tables`] adds the writers to every [`Files`].

use crate::error::{Error, Result};
use crate::output::Files;

/// The table writers of every [`Files`].
pub trait Tables: Files {
    /// A numeric table as `<stem>.csv` (with the header `names`) and as
    /// `<stem>.npy` (the same rows at full precision, for numpy; its
    /// columns are the CSV's). Every value must be finite.
    fn write_table(
        &mut self,
        stem: &str,
        names: &[String],
        rows: &mut dyn Iterator<Item = Vec<f64>>,
    ) -> Result<()> {
        let rows: Vec<Vec<f64>> = rows.collect();
        let csv = csv_table(names, rows.iter().cloned())?;
        self.write(&format!("{stem}.csv"), &csv)?;
        let a = ndarray::Array2::from_shape_fn((rows.len(), names.len()), |(i, j)| {
            rows[i].get(j).copied().unwrap_or(f64::NAN)
        });
        let name = format!("{stem}.npy");
        let bytes = npy_bytes(&a).map_err(|e| Error::write(&self.shown(&name), e))?;
        self.write(&name, &bytes)
    }

    /// A table with text columns as `<stem>.csv` and as `<stem>.npy`, a
    /// numpy structured array with one named field per column (numbers,
    /// integers, booleans, strings: [`record_table`](super::npy::record_table)).
    fn write_records(&mut self, stem: &str, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
        self.write(&format!("{stem}.csv"), &csv_records(header, rows)?)?;
        self.write(
            &format!("{stem}.npy"),
            &super::npy::record_table(header, rows),
        )
    }
}

impl<T: Files + ?Sized> Tables for T {}

/// CSV text of a table with a header row; numbers in `{:.9e}`.
pub fn csv_table(names: &[String], rows: impl Iterator<Item = Vec<f64>>) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let err = |e: csv::Error| Error::Write {
        path: "CSV table".into(),
        message: e.to_string(),
    };
    w.write_record(names).map_err(err)?;
    for (i, r) in rows.enumerate() {
        if let Some(k) = r.iter().position(|v| !v.is_finite()) {
            return Err(Error::Derived {
                quantity: format!(
                    "column {} of row {}",
                    names.get(k).map_or("?", |s| s.as_str()),
                    i + 1
                ),
                value: format!("{}", r[k]),
                inputs: "the results of this command".into(),
                rule: "every number written must be finite; nothing was written".into(),
            });
        }
        w.write_record(r.iter().map(|v| crate::numeric::sci(*v, 9)))
            .map_err(err)?;
    }
    w.into_inner().map_err(|e| Error::Write {
        path: "CSV table".into(),
        message: e.to_string(),
    })
}

/// CSV text of string records with a header row.
pub fn csv_records(header: &[&str], rows: &[Vec<String>]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let err = |e: csv::Error| Error::Write {
        path: "CSV table".into(),
        message: e.to_string(),
    };
    w.write_record(header).map_err(err)?;
    for r in rows {
        w.write_record(r).map_err(err)?;
    }
    w.into_inner().map_err(|e| Error::Write {
        path: "CSV table".into(),
        message: e.to_string(),
    })
}

/// An array as NPY bytes (then written through [`Files::write`]: every
/// error reported, the size checked; `write_npy` to a path flushed its
/// buffer on drop, where an error is lost).
pub fn npy_bytes<A, D>(a: &ndarray::ArrayBase<A, D>) -> std::result::Result<Vec<u8>, String>
where
    A: ndarray::Data,
    A::Elem: ndarray_npy::WritableElement,
    D: ndarray::Dimension,
{
    use ndarray_npy::WriteNpyExt as _;
    let mut out = Vec::new();
    a.write_npy(&mut out).map_err(|e| e.to_string())?;
    Ok(out)
}
