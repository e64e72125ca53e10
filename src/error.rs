//! The library's error type: one enum whose variants carry the numbers a
//! user needs to act (the field, the value and the rule; the time and the
//! quantity; the matrix and the pivot; the requested size and the limit).
//!
//! The physics (`model`, `solver`, `analysis`) only builds the variants
//! about values and numerics; the front end (`scenario`) and the outputs
//! (`output`, `plot`) add the file and argument variants. The binary wraps
//! them in `anyhow` for printing; the library never does.

use thiserror::Error;

/// `Result` with the library's [`enum@Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in trackdyn.
#[derive(Debug, Error)]
pub enum Error {
    /// A parameter breaks its rule.
    #[error("invalid {field} = {value}: {rule}")]
    Invalid {
        /// Dotted path of the parameter, e.g. `wagon.body_mass_kg`.
        field: String,
        /// The offending value as written.
        value: String,
        /// The rule it breaks, in words.
        rule: String,
    },
    /// A quantity derived from valid-looking inputs is non-finite or absurd.
    #[error("{quantity} = {value} (from {inputs}): {rule}")]
    Derived {
        /// Name of the derived quantity.
        quantity: String,
        /// Its value.
        value: String,
        /// The inputs it was computed from.
        inputs: String,
        /// The rule it breaks.
        rule: String,
    },
    /// A size or amount of work beyond a limit, with the estimate.
    #[error("{what} needs {requested}, more than the limit {limit}{hint}")]
    Capacity {
        /// What needs the resource (`the history in memory`).
        what: String,
        /// The estimate (`3.2 GiB`).
        requested: String,
        /// The limit.
        limit: String,
        /// How to raise the limit or reduce the need (starts with "; ").
        hint: String,
    },
    /// The static equilibrium needs every wheel to press on the rail.
    #[error("wheel {wheel} carries a non-positive static load {load_n:.1} N")]
    NonPositiveLoad {
        /// Wheel (0-based).
        wheel: usize,
        /// Its static load (N).
        load_n: f64,
    },
    /// A matrix that must be positive definite is not.
    #[error("cannot factor the {matrix}: not positive definite at {pivot}")]
    Factorisation {
        /// Which matrix.
        matrix: String,
        /// Where factorisation failed.
        pivot: String,
    },
    /// A non-finite or unbounded value appeared during a run.
    #[error("simulation unstable at t = {time:.6} s: {quantity} = {value:.4e}")]
    Unstable {
        /// Simulated time (s).
        time: f64,
        /// Name of the quantity.
        quantity: String,
        /// Its value.
        value: f64,
    },
    /// A result left the range where the model applies.
    #[error("at t = {time:.6} s: {quantity} = {value:.4e}: {rule}")]
    Unphysical {
        /// Simulated time (s).
        time: f64,
        /// Name of the quantity.
        quantity: String,
        /// Its value.
        value: f64,
        /// The range it left, in words.
        rule: String,
    },
    /// Newton on the contact compressions did not converge.
    #[error(
        "contact did not converge at t = {time:.6} s (wheel {wheel}) after {iterations} iterations"
    )]
    ContactNotConverged {
        /// Simulated time (s).
        time: f64,
        /// Wheel (0-based).
        wheel: usize,
        /// Newton iterations spent.
        iterations: usize,
    },
    /// Newton on the compressions did not converge at a gap under a sleeper.
    #[error(
        "the gap under sleeper {sleeper} did not converge at t = {time:.6} s after {iterations} iterations"
    )]
    GapNotConverged {
        /// Simulated time (s).
        time: f64,
        /// Sleeper (1-based).
        sleeper: usize,
        /// Newton iterations spent.
        iterations: usize,
    },
    /// A wheel reached the end of the modelled track.
    #[error("wheel {wheel} at x = {position:.3} m left the modelled track (0..{length:.3} m) at t = {time:.6} s")]
    LeftTrack {
        /// Simulated time (s).
        time: f64,
        /// The wheel as messages name it: its number from 1 for one
        /// vehicle, its name in a train (`v1a4`).
        wheel: String,
        /// Its position (m).
        position: f64,
        /// Length of the modelled track (m).
        length: f64,
    },
    /// An eigenvalue solver failed.
    #[error("eigenanalysis failed: {0}")]
    Eigen(String),
    /// A file could not be read. The cause is part of the message and not
    /// a `source` too: an error chain would print it twice.
    #[error("cannot read {path}: {cause}")]
    Read {
        /// The file.
        path: String,
        /// The I/O error.
        cause: std::io::Error,
    },
    /// A scenario (file or `--set` value) does not fit the schema.
    #[error("{origin}: {message}")]
    Parse {
        /// Where the text came from (a file or `--set`).
        origin: String,
        /// What does not fit.
        message: String,
    },
    /// A `--set key=value` argument is malformed or addresses nothing.
    #[error("--set {arg}: {message}")]
    Override {
        /// The argument as given.
        arg: String,
        /// What is wrong with it.
        message: String,
    },
    /// An output could not be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The path.
        path: String,
        /// The cause.
        message: String,
    },
    /// The run was stopped from outside (signal) before it finished.
    #[error("interrupted at t = {time:.6} s ({reason}); no outputs were written")]
    Interrupted {
        /// Simulated time (s).
        time: f64,
        /// The signal or reason.
        reason: String,
    },
    /// A rule's message already phrased in the caller's terms (a
    /// command's option names).
    #[error("{0}")]
    Message(String),
    /// A step of a job failed (the cause is part of the message, not a
    /// `source`: an error chain would print it twice).
    #[error("{context}: {cause}")]
    Failed {
        /// The step that failed.
        context: String,
        /// Its error.
        cause: Box<Error>,
    },
}

/// A value as messages show it: a number written out in hundreds of digits
/// (`1e-300` through `Display`) in its short round-trip form instead.
fn short_number(v: String) -> String {
    if v.len() <= 24 {
        return v;
    }
    // Every run of number characters longer than 24 that parses as a float.
    let mut out = String::with_capacity(v.len());
    let mut run = String::new();
    let flush = |run: &mut String, out: &mut String| {
        match run.parse::<f64>() {
            Ok(x) if run.len() > 24 => out.push_str(&format!("{x:?}")),
            _ => out.push_str(run),
        }
        run.clear();
    };
    for c in v.chars() {
        if c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E') {
            run.push(c);
        } else {
            flush(&mut run, &mut out);
            out.push(c);
        }
    }
    flush(&mut run, &mut out);
    out
}

impl Error {
    /// An [`Error::Invalid`] from a field path, the offending value and the rule.
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        Error::Invalid {
            field: field.into(),
            value: short_number(value.to_string()),
            rule: rule.into(),
        }
    }

    /// An [`Error::Write`] for `path`.
    pub fn write(path: &std::path::Path, message: impl std::fmt::Display) -> Self {
        Error::Write {
            path: path.display().to_string(),
            message: message.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_are_shown_short() {
        let e = Error::invalid("wagon.wheelset_base_m", 1e-300, "rule");
        assert_eq!(
            e.to_string(),
            "invalid wagon.wheelset_base_m = 1e-300: rule"
        );
        let e = Error::invalid("x", 0.1 + 0.2, "rule");
        assert_eq!(e.to_string(), "invalid x = 0.30000000000000004: rule");
        let e = Error::invalid("x", format!("[{}, 30]", 1e300), "rule");
        assert_eq!(e.to_string(), "invalid x = [1e300, 30]: rule");
        let e = Error::invalid("x", "\"fra9\"", "rule");
        assert_eq!(e.to_string(), "invalid x = \"fra9\": rule");
    }
}
