//! Parameter rules: finite, signed and inside a physically meaningful range,
//! each with one readable message naming the field, the value and the rule.
//!
//! The upper limits are generous (no real track or wagon comes near them);
//! they exist so that a typo such as `1e300` is an error at once instead of
//! an overflow deep inside a factorisation.

use std::cell::RefCell;

use crate::error::{Error, Result};

thread_local! {
    /// The rules met while [`collect_rules`] runs on this thread, as
    /// `(field, rule)`. Each rule is written once, where it is checked: the
    /// check records its own text, so `trackdyn config` prints the rules
    /// the validation applies and the two cannot drift apart.
    static RULES: RefCell<Option<Vec<(String, String)>>> = const { RefCell::new(None) };
}

/// Record `rule` for `field` if [`collect_rules`] is running; a second
/// rule of the same field is appended after a `;`, a repeated one kept once.
pub fn note(field: &str, rule: impl FnOnce() -> String) {
    RULES.with(|r| {
        if let Some(list) = r.borrow_mut().as_mut() {
            let rule = rule();
            match list.iter_mut().find(|(f, _)| f == field) {
                Some((_, text)) if text.split("; ").any(|t| t == rule) => {}
                Some((_, text)) => {
                    text.push_str("; ");
                    text.push_str(&rule);
                }
                None => list.push((field.to_string(), rule)),
            }
        }
    });
}

/// Run `f` (a validation) and return, beside its result, the rule of
/// every field it checked, fields as the messages name them
/// (`excitation[0].depth_m`).
pub fn collect_rules<T>(f: impl FnOnce() -> T) -> (T, Vec<(String, String)>) {
    RULES.with(|r| *r.borrow_mut() = Some(Vec::new()));
    let out = f();
    let rules = RULES.with(|r| r.borrow_mut().take()).unwrap_or_default();
    (out, rules)
}

/// Largest mass (kg) of one body.
pub const MAX_MASS_KG: f64 = 1e8;
/// Largest pitch inertia (kg·m²).
pub const MAX_INERTIA_KG_M2: f64 = 1e10;
/// Largest spring stiffness (N/m).
pub const MAX_STIFFNESS_N_PER_M: f64 = 1e14;
/// Smallest stiffness of a suspension spring or of a derived track spring
/// (N/m): real ones are 1e4 and more; far below, the static solve of what
/// the spring holds loses its digits (a primary spring of 1e-300 N/m left
/// the bogies floating and the factorisation failing).
pub const MIN_SPRING_N_PER_M: f64 = 1.0;
/// Smallest rail-seat dimension (m): a millimetre.
pub const MIN_SEAT_M: f64 = 1e-3;
/// Largest damping coefficient (N·s/m).
pub const MAX_DAMPING_N_S_PER_M: f64 = 1e12;
/// Largest elastic modulus (Pa); 1e16 still lets a test make the rail's
/// shear stiffness "rigid".
pub const MAX_MODULUS_PA: f64 = 1e16;
/// Largest subgrade modulus (N/m³).
pub const MAX_SUBGRADE_MODULUS_N_PER_M3: f64 = 1e14;
/// Largest length or distance (m).
pub const MAX_LENGTH_M: f64 = 1e5;
/// Largest magnitude of a position on the line (m): 10 000 km. Beyond
/// ~1e13 m a double cannot tell samples a few centimetres apart (at 1e15 m
/// its step is 0.125 m); within this bound it resolves 2 nm.
pub const MAX_POSITION_M: f64 = 1e7;
/// Largest cross-section area (m²) and second moment (m⁴).
pub const MAX_SECTION: f64 = 1.0;
/// Largest running speed (km/h).
pub const MAX_SPEED_KMH: f64 = 1000.0;
/// Largest Hertz constant (N/m^1.5).
pub const MAX_HERTZ_N_PER_M1_5: f64 = 1e14;

/// A number as messages show it: shortest round-trip form, exponent for
/// very large or small magnitudes (`1e300`, not 301 digits).
pub fn num(v: f64) -> String {
    format!("{v:?}")
}

/// A limit as a rule states it: plain between 1e-3 and 1e5 (`0.05`,
/// `1000`), an exponent outside (`1e14`).
fn limit(v: f64) -> String {
    if (1e-3..1e5).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `prefix.name`.
pub fn field(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    }
}

/// Finite and strictly positive, at most `max`.
pub fn positive(field: &str, v: f64, max: f64) -> Result<()> {
    note(field, || format!("> 0, <= {}", limit(max)));
    check_finite(field, v)?;
    if v <= 0.0 {
        return Err(Error::invalid(field, num(v), "must be positive"));
    }
    at_most(field, v, max)
}

/// Finite, at least `min` (a floor below any physical value) and at most
/// `max`. Floors keep the model's scales within what double precision and
/// the contact solution resolve: a 1e-300 kg bogie passes "positive" but
/// gives NaN at the first step.
pub fn between(field: &str, v: f64, min: f64, max: f64) -> Result<()> {
    note(field, || format!("{} <= x <= {}", limit(min), limit(max)));
    check_finite(field, v)?;
    if v <= 0.0 && min > 0.0 {
        return Err(Error::invalid(
            field,
            num(v),
            format!("must be positive (at least {min:e})"),
        ));
    }
    if v < min {
        return Err(Error::invalid(
            field,
            num(v),
            format!("must be at least {min:e} (less is below any physical value)"),
        ));
    }
    at_most(field, v, max)
}

/// Smallest mass (kg) of a body of the model (wagon parts, wheel, sleeper).
pub const MIN_MASS_KG: f64 = 0.1;
/// Smallest pitch inertia (kg·m²).
pub const MIN_INERTIA_KG_M2: f64 = 0.1;

/// Finite and `>= 0`, at most `max`.
pub fn non_negative(field: &str, v: f64, max: f64) -> Result<()> {
    note(field, || format!(">= 0, <= {}", limit(max)));
    check_finite(field, v)?;
    if v < 0.0 {
        return Err(Error::invalid(
            field,
            num(v),
            "must be a finite number >= 0",
        ));
    }
    at_most(field, v, max)
}

/// A finite number.
pub fn finite(field: &str, v: f64) -> Result<()> {
    note(field, || "finite".into());
    check_finite(field, v)
}

fn check_finite(field: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(Error::invalid(field, num(v), "must be a finite number"));
    }
    Ok(())
}

fn at_most(field: &str, v: f64, max: f64) -> Result<()> {
    if v > max {
        return Err(Error::invalid(
            field,
            num(v),
            format!("must not exceed {max:e} (beyond any physical value)"),
        ));
    }
    Ok(())
}

/// Finite and inside the open interval `(lo, hi)`.
pub fn open_interval(field: &str, v: f64, lo: f64, hi: f64, what: &str) -> Result<()> {
    note(field, || format!("{what} in ({lo}, {hi})"));
    if !(v.is_finite() && v > lo && v < hi) {
        return Err(Error::invalid(
            field,
            num(v),
            format!("must be {what} in ({lo}, {hi})"),
        ));
    }
    Ok(())
}

/// An integer count in `lo..=hi`.
pub fn count(field: &str, n: usize, lo: usize, hi: usize) -> Result<()> {
    note(field, || format!("integer in {lo}..={hi}"));
    if n < lo {
        return Err(Error::invalid(field, n, format!("must be at least {lo}")));
    }
    if n > hi {
        return Err(Error::invalid(
            field,
            n,
            format!("must be at most {hi} (raise the limit in the rule if you really need more)"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_field_value_and_rule() {
        let e = positive("wagon.body_mass_kg", -5.0, MAX_MASS_KG)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("wagon.body_mass_kg") && e.contains("-5") && e.contains("must be positive")
        );
        let e = positive("rail.youngs_modulus_pa", 1e300, MAX_MODULUS_PA)
            .unwrap_err()
            .to_string();
        assert!(e.contains("1e300") && e.contains("must not exceed"), "{e}");
        let e = non_negative("pad.damping_n_s_per_m", f64::NAN, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("NaN") && e.contains("finite"), "{e}");
        assert!(open_interval("x", 0.5, -1.0, 0.5, "a ratio").is_err());
        assert!(count("n", 0, 1, 10).is_err() && count("n", 11, 1, 10).is_err());
        assert!(count("n", 5, 1, 10).is_ok());
    }

    #[test]
    fn checks_record_their_rules_only_when_asked() {
        let (r, rules) = collect_rules(|| {
            positive("a", 1.0, 1e3)?;
            between("b", 2.0, 0.1, 10.0)?;
            count("c", 3, 1, 9)?;
            positive("a", 2.0, 1e3)?;
            note("c", || "odd".into());
            Ok::<(), Error>(())
        });
        assert!(r.is_ok());
        assert_eq!(
            rules,
            vec![
                ("a".to_string(), "> 0, <= 1000".to_string()),
                ("b".to_string(), "0.1 <= x <= 10".to_string()),
                ("c".to_string(), "integer in 1..=9; odd".to_string()),
            ]
        );
        // Outside collect_rules nothing is kept.
        positive("d", 1.0, 1.0).unwrap();
        assert!(collect_rules(|| ()).1.is_empty());
    }
}
