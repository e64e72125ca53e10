//! The paper's four examples against the values Sun & Dhanasekar (2002)
//! state for them (§4, Figs. 6–13), each from its scenario in `analyses/`
//! run as written.

use super::Ctx;
use crate::error::Result;
use crate::report::validation::{Check, Spec, Tolerance};

fn spec<'a>(name: &'a str, quantity: &'a str, source: &'a str) -> Spec<'a> {
    Spec {
        group: "paper",
        name,
        quantity,
        source,
    }
}

/// Example 1 (Dong et al. 1994; one wheel, two-layer track, 148 km/h):
/// the contact-force period against d/V, the settled mean force against
/// the static load, the wheel − rail displacement against the Hertz
/// compression (Eq. 5) and against the paper's "about 0.1 mm".
pub(super) fn example1(ctx: &Ctx) -> Result<Vec<Check>> {
    let sc = ctx.load("dong-1994", &[])?;
    let out = sc.build()?.run(&mut [])?;
    let s = &out.summary;
    let d = sc.model.track.sleeper_spacing_m;
    let v = sc.speed_m_per_s();
    let period = s.readings.dominant_period_s[0].unwrap_or(f64::NAN);
    let mean = s.readings.settled_mean_contact_force_n[0].unwrap_or(f64::NAN);
    let p0 = s.static_wheel_load_n[0];
    let dz = s.readings.settled_wheel_minus_rail_m[0].unwrap_or(f64::NAN);
    let hertz = (mean / s.hertz_constant_n_per_m1_5).powf(2.0 / 3.0);
    Ok(vec![
        Check::new(
            spec(
                "Example 1: contact-force period",
                "period (s)",
                "Sun & Dhanasekar (2002), §4.1: 0.0192 s, the sleeper-passing period",
            ),
            period,
            Some(d / v),
            format!("d/V = {d} m / {:.3} m/s", v),
            Tolerance::Relative { of: 0.005 },
        ),
        Check::new(
            spec(
                "Example 1: settled mean contact force",
                "force (N)",
                "statics: the wheel carries its load",
            ),
            mean,
            Some(p0),
            "static wheel load, Table 3",
            Tolerance::Relative { of: 0.001 },
        ),
        Check::new(
            spec(
                "Example 1: wheel − rail displacement, Hertz",
                "displacement (m)",
                "closed form: Hertz, Eq. (5), δ = (P/C_H)^(2/3)",
            ),
            dz,
            Some(hertz),
            format!(
                "(P/C_H)^(2/3), P = {mean:.0} N, C_H = {:.3e} N/m^1.5",
                s.hertz_constant_n_per_m1_5
            ),
            Tolerance::Relative { of: 0.01 },
        ),
        Check::new(
            spec(
                "Example 1: wheel − rail displacement, paper",
                "displacement (m)",
                "Sun & Dhanasekar (2002), §4.1: about 0.1 mm",
            ),
            dz,
            Some(1e-4),
            "about 0.1 mm (read off a figure)",
            Tolerance::Relative { of: 0.25 },
        ),
    ])
}

/// Example 2 (Newton & Clark 1979; rail indentation, 117 km/h): the
/// leading wheel leaves the rail, the secondary suspension force is
/// almost unchanged.
pub(super) fn example2(ctx: &Ctx) -> Result<Vec<Check>> {
    let out = ctx.load("newton-clark-1979", &[])?.build()?.run(&mut [])?;
    let s = &out.summary;
    let mut checks = vec![Check::new(
        spec(
            "Example 2: the leading wheel leaves the rail",
            "contact loss (s)",
            "Sun & Dhanasekar (2002), §4.2: the wheel loses contact",
        ),
        s.contact_loss_duration_s[3],
        None,
        "a loss of contact longer than 5 steps",
        Tolerance::AtLeast {
            limit: 5.0 * s.dt_s,
        },
    )];
    let worst = s
        .readings
        .suspension_force_range
        .iter()
        .filter(|(n, _)| n.starts_with("secondary"))
        .map(|(_, r)| *r)
        .fold(0.0, f64::max);
    checks.push(Check::new(
        spec(
            "Example 2: secondary suspension force",
            "(max − min)/static (1)",
            "Sun & Dhanasekar (2002), §4.2: almost unchanged",
        ),
        worst,
        None,
        "almost unchanged: within 2 % of static",
        Tolerance::AtMost { limit: 0.02 },
    ));
    Ok(checks)
}

/// Example 3 (Fermér & Nielsen 1995; wheel flat, 70 km/h): the first
/// positive peak against "about 1.5 × static", the wheel displacement rise
/// against the paper's 11 %.
pub(super) fn example3(ctx: &Ctx) -> Result<Vec<Check>> {
    let out = ctx
        .load("fermer-nielsen-1995", &[])?
        .build()?
        .run(&mut [])?;
    let s = &out.summary;
    let p0 = s.static_wheel_load_n[3];
    let first = s.first_positive_peak[3]
        .map(|(_, p)| p / p0)
        .unwrap_or(f64::NAN);
    let rise = s.readings.wheel_displacement_rise[3].unwrap_or(f64::NAN);
    Ok(vec![
        Check::new(
            spec("Example 3: first positive peak of the flat", "peak / static (1)", "Sun & Dhanasekar (2002), §4.3: about 1.5"),
            first,
            Some(1.5),
            "about 1.5 (read off a figure)",
            Tolerance::Relative { of: 0.1 },
        ),
        Check::new(
            spec("Example 3: wheel displacement rise", "rise (1)", "Sun & Dhanasekar (2002), §4.3: about 11 %"),
            rise,
            Some(0.11),
            "about 11 %",
            Tolerance::Relative { of: 0.3 },
        )
        .known_difference(
            "the paper does not say what \"average displacement\" it divides by; trackdyn measures the rise from the static position",
            (0.03, 0.04),
        ),
    ])
}

/// Example 4 (Zhai 1996; dipped joint, 48.7 km/h): the peak against the
/// paper's "about 2 × static", and no separation.
pub(super) fn example4(ctx: &Ctx) -> Result<Vec<Check>> {
    let out = ctx.load("zhai-1996", &[])?.build()?.run(&mut [])?;
    let s = &out.summary;
    let loss: f64 = s.contact_loss_duration_s.iter().sum();
    Ok(vec![
        Check::new(
            spec("Example 4: peak of the dipped joint", "peak / static (1)", "Sun & Dhanasekar (2002), §4.4: about 2"),
            s.peak_factor[3],
            Some(2.0),
            "about 2 (read off a figure)",
            Tolerance::Relative { of: 0.15 },
        )
        .known_difference(
            "every reading of what the paper leaves open gives 1.43–1.59 (wheelset mass, the joint as geometry or as the Table 2 impulse, 120 rail modes); where the paper applied its impulse, and on what mass, is not stated",
            (1.40, 1.60),
        ),
        Check::new(
            spec("Example 4: no separation", "contact loss, all wheels (s)", "Sun & Dhanasekar (2002), §4.4: the wheel stays on the rail"),
            loss,
            None,
            "none",
            Tolerance::AtMost { limit: 0.0 },
        ),
    ])
}
