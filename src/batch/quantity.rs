//! The scalar results of a run that a Monte Carlo study summarises
//! (`trackdyn montecarlo --quantity NAME`): each a column of `runs.csv`,
//! with its statistics in `stats.json` and `stats.md` and its exceedance
//! and histogram figures.

use serde::Serialize;

use super::Realisation;
use crate::error::{Error, Result};

/// One scalar of a run's results.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Quantity {
    /// The largest contact force of any wheel (N).
    MaxContactForce,
    /// The largest P1 and P2 over the wheels and impacts (N; none without
    /// an impact).
    P1,
    /// P2 of the run's defect (N).
    P2,
    /// The largest contact force over the static load of its wheel (-).
    DynamicFactor,
    /// The smallest contact force of any wheel (N).
    MinContactForce,
    /// The largest standard deviation of a wheel's contact force (N).
    ContactForceStd,
    /// The longest total contact loss of a wheel (s).
    ContactLoss,
    /// The largest compression of a secondary, of a primary suspension (N).
    SecondaryForce,
    /// Largest primary suspension force (N).
    PrimaryForce,
}

impl From<Quantity> for String {
    fn from(q: Quantity) -> String {
        q.name().to_string()
    }
}

impl TryFrom<String> for Quantity {
    type Error = Error;
    fn try_from(s: String) -> Result<Quantity> {
        Quantity::parse(&s)
    }
}

impl Quantity {
    /// Every quantity, in `runs.csv` order.
    pub const ALL: [Quantity; 9] = [
        Quantity::MaxContactForce,
        Quantity::P1,
        Quantity::P2,
        Quantity::DynamicFactor,
        Quantity::MinContactForce,
        Quantity::ContactForceStd,
        Quantity::ContactLoss,
        Quantity::SecondaryForce,
        Quantity::PrimaryForce,
    ];

    /// Its column name (SI unit in the name).
    pub fn name(self) -> &'static str {
        match self {
            Quantity::MaxContactForce => "max_contact_force_n",
            Quantity::P1 => "p1_max_n",
            Quantity::P2 => "p2_max_n",
            Quantity::DynamicFactor => "dynamic_factor",
            Quantity::MinContactForce => "min_contact_force_n",
            Quantity::ContactForceStd => "contact_force_std_n",
            Quantity::ContactLoss => "contact_loss_max_s",
            Quantity::SecondaryForce => "secondary_force_max_n",
            Quantity::PrimaryForce => "primary_force_max_n",
        }
    }

    /// In words, for titles and axes.
    pub fn words(self) -> &'static str {
        match self {
            Quantity::MaxContactForce => "largest contact force",
            Quantity::P1 => "largest P1",
            Quantity::P2 => "largest P2",
            Quantity::DynamicFactor => "dynamic factor (largest force over static)",
            Quantity::MinContactForce => "smallest contact force",
            Quantity::ContactForceStd => "contact-force standard deviation",
            Quantity::ContactLoss => "longest contact loss",
            Quantity::SecondaryForce => "largest secondary suspension force",
            Quantity::PrimaryForce => "largest primary suspension force",
        }
    }

    /// The factor from SI to the unit figures and `stats.md` use, and that
    /// unit.
    pub fn display_unit(self) -> (f64, &'static str) {
        match self {
            Quantity::DynamicFactor => (1.0, "-"),
            Quantity::ContactLoss => (1e3, "ms"),
            _ => (1e-3, "kN"),
        }
    }

    /// By its column name, or `p1`, `p2` for short.
    pub fn parse(s: &str) -> Result<Self> {
        let s = s.trim();
        match s {
            "p1" | "P1" => return Ok(Quantity::P1),
            "p2" | "P2" => return Ok(Quantity::P2),
            _ => {}
        }
        Quantity::ALL
            .into_iter()
            .find(|q| q.name() == s)
            .ok_or_else(|| {
                let all: Vec<&str> = Quantity::ALL.iter().map(|q| q.name()).collect();
                Error::invalid(
                    "--quantity",
                    s,
                    format!("must be one of {} (or p1, p2)", all.join(", ")),
                )
            })
    }

    /// Its value in one realisation (None: the run has none, e.g. no
    /// impact for P1/P2).
    pub fn of(self, r: &Realisation) -> Option<f64> {
        match self {
            Quantity::MaxContactForce => Some(r.max_contact_force_n),
            Quantity::P1 => r.p1_max_n,
            Quantity::P2 => r.p2_max_n,
            Quantity::DynamicFactor => Some(r.dynamic_factor),
            Quantity::MinContactForce => Some(r.min_contact_force_n),
            Quantity::ContactForceStd => Some(r.contact_force_std_n),
            Quantity::ContactLoss => Some(r.contact_loss_max_s),
            Quantity::SecondaryForce => r.secondary_force_max_n,
            Quantity::PrimaryForce => r.primary_force_max_n,
        }
    }
}

/// The quantities of a `--quantity` list, each once, in the order given;
/// the largest contact force when the list is empty.
pub fn parse_list(names: &[String]) -> Result<Vec<Quantity>> {
    let mut out = Vec::new();
    for n in names {
        let q = Quantity::parse(n)?;
        if !out.contains(&q) {
            out.push(q);
        }
    }
    if out.is_empty() {
        out.push(Quantity::MaxContactForce);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_and_typos_are_named() {
        for q in Quantity::ALL {
            assert_eq!(Quantity::parse(q.name()).unwrap(), q);
        }
        assert_eq!(Quantity::parse("p2").unwrap(), Quantity::P2);
        let e = Quantity::parse("p3").unwrap_err().to_string();
        assert!(e.contains("--quantity") && e.contains("p2_max_n"), "{e}");
    }
}
