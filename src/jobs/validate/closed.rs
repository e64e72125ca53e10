//! The model against closed forms: the pinned–pinned frequency, a rail on
//! a Winkler foundation, the simply supported Timoshenko beam, the moving
//! load's critical-speed trend, and the Jenkins P2 of a dipped joint.

use std::fmt::Write as _;

use super::cases::beam;
use super::{Ctx, Outcome};
use crate::analysis::modes::ModalAnalysis;
use crate::error::Result;
use crate::model::rail::pinned_pinned_frequency_hz;
use crate::plot::{Chart, Figure};
use crate::report::validation::{Check, Spec, Tolerance};
use crate::scenario::Scenario;
use crate::solver::statics::track_static_stiffness;

fn spec<'a>(name: &'a str, quantity: &'a str, source: &'a str) -> Spec<'a> {
    Spec {
        group: "closed forms",
        name,
        quantity,
        source,
    }
}

/// The pinned–pinned mode of Example 1's track (labelled by the modal
/// analysis) against the Timoshenko beam's first mode on a span of one
/// sleeper spacing (pinned at both ends).
pub(super) fn pinned_pinned(ctx: &Ctx) -> Result<Vec<Check>> {
    let sc = ctx.load("dong-1994", &["run.duration_s=0.01", "track.sleepers=40"])?;
    let sim = sc.build()?;
    let m = ModalAnalysis::compute(&sim.system, 2000.0, false)?;
    let pp = m
        .info
        .iter()
        .find(|i| i.label.starts_with("pinned-pinned"))
        .map(|i| i.frequency_hz)
        .unwrap_or(f64::NAN);
    let d = sc.model.track.sleeper_spacing_m;
    let formula = pinned_pinned_frequency_hz(sim.system.track.rail.section, d);
    Ok(vec![Check::new(
        spec(
            "pinned–pinned frequency",
            "frequency (Hz)",
            "closed form: Timoshenko beam pinned at both ends (Timoshenko 1921; Knothe & Grassie 1993)",
        ),
        pp,
        Some(formula),
        format!("span d = {d} m, Table 3 rail"),
        Tolerance::Relative { of: 0.03 },
    )
    .note("the pads are not rigid pins: the rail above the sleepers moves a little, and the mode sits slightly below the formula")])
}

const EI: f64 = 2.07e11 * 2.35e-5;

/// An Euler rail (shear made stiff) on supports every 0.15 m of 15 MN/m:
/// foundation modulus k = 1e8 N/m², β = (k/4EI)^¼, P/w₀ = 2k/β
/// (Hetényi 1946), at mid-span and above a sleeper.
pub(super) fn winkler(_ctx: &Ctx) -> Result<Vec<Check>> {
    let (d, kp) = (0.15, 15e6);
    let sys = beam(400, d, 1600, 8.1e14, kp)?.build()?.system;
    let k = kp / d;
    let beta = (k / (4.0 * EI)).powf(0.25);
    let winkler = 2.0 * k / beta;
    let mid = 200.0 * d;
    let words = format!("2k/β, k = {k:.3e} N/m², β = {beta:.4} 1/m");
    let source = "closed form: infinite Euler beam on a Winkler foundation (Hetényi 1946)";
    Ok(vec![
        Check::new(
            spec(
                "Winkler beam, load at mid-span",
                "static stiffness (N/m)",
                source,
            ),
            track_static_stiffness(&sys, mid, 1e5)?,
            Some(winkler),
            words.clone(),
            Tolerance::Relative { of: 0.02 },
        ),
        Check::new(
            spec(
                "Winkler beam, load above a sleeper",
                "static stiffness (N/m)",
                source,
            ),
            track_static_stiffness(&sys, mid + d / 2.0, 1e5)?,
            Some(winkler),
            words,
            Tolerance::Relative { of: 0.02 },
        ),
    ])
}

/// The modal rail alone (two supports with negligible pads 2 m apart):
/// centre deflection `P L³/(48 EI) + P L/(4 κGA)`.
pub(super) fn timoshenko_beam(_ctx: &Ctx) -> Result<Vec<Check>> {
    let sys = beam(2, 1.0, 4000, 8.1e10, 1e-6)?.build()?.system;
    let (l, kga): (f64, f64) = (2.0, 0.34 * 8.1e10 * 7.17e-3);
    let exact = l.powi(3) / (48.0 * EI) + l / (4.0 * kga);
    Ok(vec![Check::new(
        spec(
            "simply supported Timoshenko beam",
            "centre flexibility (m/N)",
            "closed form: Timoshenko beam, bending plus shear deflection",
        ),
        1.0 / track_static_stiffness(&sys, 1.0, 1.0)?,
        Some(exact),
        "L³/(48 EI) + L/(4 κGA), L = 2 m, 4000 modes",
        Tolerance::Relative { of: 1e-4 },
    )])
}

/// A constant load moving on an Euler beam on a damped Winkler foundation:
/// the rail deflection under the load against the undamped closed form's
/// amplification `1/√(1 − (v/v_cr)²)`, `v_cr = (4kEI/m²)^¼` (Frýba 1999,
/// §4). A soft rail (EI/100) on a soft foundation puts `v_cr` at 92 m/s so
/// that the trend shows at train speeds; supports every 0.05 m (βd =
/// 0.085), light damping (5 % of the foundation's), a 10 kg wheel.
pub(super) fn moving_load(ctx: &Ctx) -> Result<Outcome> {
    let (d, k, ei, rho_a, ms): (f64, f64, f64, f64, f64) =
        (0.05, 1.6e6, 2.07e11 * 2.35e-7, 56.0, 0.5);
    let m = rho_a + ms / d;
    let v_cr = (4.0 * k * ei / (m * m)).powf(0.25);
    let omega = (k / m).sqrt();
    let c = 2.0 * 0.05 * m * omega;
    let p = 20e3;
    let beta = (k / (4.0 * ei)).powf(0.25);
    let w0 = p * beta / (2.0 * k);
    let ratios: &[f64] = if ctx.quick {
        &[0.1, 0.5, 0.7]
    } else {
        &[0.1, 0.3, 0.5, 0.6, 0.7, 0.8]
    };
    let mut measured = Vec::new();
    for &r in ratios {
        let v = r * v_cr;
        let text = MOVING
            .replace("SPEED", &format!("{}", v * 3.6))
            .replace("SUPPORT_K", &format!("{:e}", k * d))
            .replace("SUPPORT_C", &format!("{:e}", c * d))
            .replace("SLEEPER_M", &format!("{ms}"))
            .replace("SPACING", &format!("{d}"))
            .replace("LOAD", &format!("{p:e}"));
        let sc = Scenario::from_toml_str(&text, &[], "validation moving load")?;
        let out = sc.build()?.run(&mut [])?;
        let t = out.history.column("time_s").unwrap_or_default();
        let w = out
            .history
            .column("rail_displacement_m_w1")
            .unwrap_or_default();
        let from = 0.75 * t.last().copied().unwrap_or(0.0);
        let tail: Vec<f64> = t
            .iter()
            .zip(&w)
            .filter(|(t, _)| **t >= from)
            .map(|(_, w)| *w)
            .collect();
        measured.push(tail.iter().sum::<f64>() / tail.len().max(1) as f64);
    }
    let amp = |r: f64| 1.0 / (1.0 - r * r).sqrt();
    let source =
        "closed form: moving constant load on a beam on an elastic foundation (Frýba 1999, §4)";
    let mut checks = vec![Check::new(
        spec(
            "moving load at 0.1 v_cr: deflection under the load",
            "deflection (m)",
            source,
        ),
        measured[0],
        Some(w0 * amp(ratios[0])),
        format!("Pβ/(2k) / √(1 − 0.01), P = 20 kN, k = {k:.2e} N/m², β = {beta:.3} 1/m"),
        Tolerance::Relative { of: 0.02 },
    )];
    let mut words = String::new();
    for (i, &r) in ratios.iter().enumerate().skip(1) {
        let _ = write!(words, "{r} ");
        checks.push(Check::new(
            spec(
                &format!("moving load at {r} v_cr: amplification"),
                "w(v) / w(0.1 v_cr) (1)",
                source,
            ),
            measured[i] / measured[0],
            Some(amp(r) / amp(ratios[0])),
            format!("√(1 − 0.01) / √(1 − {:.2}), v_cr = {v_cr:.1} m/s", r * r),
            Tolerance::Relative { of: 0.02 },
        ));
    }
    let fine: Vec<f64> = (0..=80).map(|i| 0.01 * i as f64).collect();
    let chart = Chart::new(
        "Moving load: deflection under the load against speed",
        "speed / critical speed v/v_cr",
        "deflection / static w/w0",
    )
    .with(
        "closed form, undamped",
        &fine,
        &fine.iter().map(|r| amp(*r)).collect::<Vec<_>>(),
    )
    .with_points(
        "trackdyn",
        ratios,
        &measured.iter().map(|w| w / w0).collect::<Vec<_>>(),
    );
    Ok((
        checks,
        vec![(
            "moving_load".into(),
            Figure::new(&chart.title.clone(), vec![chart]),
        )],
    ))
}

const MOVING: &str = r#"
title = "moving load"
[run]
speed_kmh = SPEED
duration_s = 0.8
dt_s = 5e-5
track_self_weight = false
[single_wheel]
wheel_mass_kg = 10.0
static_wheel_load_n = LOAD
wheel_radius_m = 0.5
[track]
layers = "two"
sleeper_spacing_m = SPACING
window = true
end_margin_m = 6.0
[rail]
mass_per_length_kg_per_m = 56.0
area_m2 = 7.17e-3
youngs_modulus_pa = 2.07e11
shear_modulus_pa = 8.1e14
second_moment_m4 = 2.35e-7
shear_coefficient = 0.34
[pad]
stiffness_n_per_m = 1e9
damping_n_s_per_m = 0.0
[sleeper]
mass_kg = SLEEPER_M
[ballast_support]
stiffness_n_per_m = SUPPORT_K
damping_n_s_per_m = SUPPORT_C
[contact]
hertz_constant_n_per_m1_5 = 1e11
[output]
record_every = 10
"#;

/// The dipped joint of Example 4 over speed: the model's dynamic part
/// `P2 − P0` rises linearly in V as the Jenkins et al. (1974) formula's
/// does (correlation ≥ 0.99), and its P2 at the example's speed against
/// the formula's (a known difference: the formula's lumped track is not
/// the model's).
pub(super) fn jenkins(ctx: &Ctx) -> Result<Outcome> {
    let speeds: &[f64] = if ctx.quick {
        &[20.0, 80.0, 150.0]
    } else {
        &[20.0, 50.0, 80.0, 110.0, 150.0]
    };
    let mut rows = Vec::new();
    for &v in speeds {
        let out = ctx.run("zhai-1996", &[&format!("run.speed_kmh={v}")])?;
        let j =
            out.summary.jenkins.clone().ok_or_else(|| {
                crate::Error::Message("Example 4 has no Jenkins reference".into())
            })?;
        let p2 = out.summary.impacts[3]
            .impacts
            .first()
            .map(|i| i.p2_n)
            .unwrap_or(f64::NAN);
        rows.push((v, p2, j.p2_n, j.static_wheel_load_n));
    }
    let n = rows.len() as f64;
    let (mx, my) = (
        rows.iter().map(|r| r.0).sum::<f64>() / n,
        rows.iter().map(|r| r.1 - r.3).sum::<f64>() / n,
    );
    let sxy: f64 = rows.iter().map(|r| (r.0 - mx) * (r.1 - r.3 - my)).sum();
    let sxx: f64 = rows.iter().map(|r| (r.0 - mx).powi(2)).sum();
    let syy: f64 = rows.iter().map(|r| (r.1 - r.3 - my).powi(2)).sum();
    let corr = sxy / (sxx * syy).sqrt();
    let source = "Jenkins et al. (1974), P2 of a dipped joint";
    let at = ctx.run("zhai-1996", &[])?;
    let j = at
        .summary
        .jenkins
        .clone()
        .ok_or_else(|| crate::Error::Message("Example 4 has no Jenkins reference".into()))?;
    let p2 = at.summary.impacts[3]
        .impacts
        .first()
        .map(|i| i.p2_n)
        .unwrap_or(f64::NAN);
    let checks = vec![
        Check::new(
            spec("Jenkins: P2 − P0 linear in speed", "correlation of P2 − P0 with V (1)", source),
            corr,
            None,
            format!("the formula is linear in V; speeds {speeds:?} km/h"),
            Tolerance::AtLeast { limit: 0.99 },
        ),
        Check::new(
            spec("Jenkins: P2 of Example 4", "P2 (N)", source),
            p2,
            Some(j.p2_n),
            format!(
                "the formula with the model's P2 mode ({:.1} Hz): K_t {:.3e} N/m, M_t {:.0} kg, C_t {:.3e} N·s/m",
                j.p2_mode_hz, j.track_stiffness_n_per_m, j.track_mass_kg, j.track_damping_n_s_per_m
            ),
            Tolerance::Relative { of: 0.1 },
        )
        .known_difference(
            "the formula lumps the track into one mass–spring–damper; the model's P2 is 0.71–0.94 of it over 20–150 km/h, and its dynamic part about 0.22 of the formula's",
            (100e3, 110e3),
        ),
    ];
    let v: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let chart = Chart::new("Dipped joint: P2 against speed", "speed (km/h)", "P2 (kN)")
        .with_markers(
            "trackdyn",
            &v,
            &rows.iter().map(|r| r.1 / 1e3).collect::<Vec<_>>(),
        )
        .with_markers(
            "Jenkins et al. (1974)",
            &v,
            &rows.iter().map(|r| r.2 / 1e3).collect::<Vec<_>>(),
        );
    Ok((
        checks,
        vec![(
            "jenkins".into(),
            Figure::new(&chart.title.clone(), vec![chart]),
        )],
    ))
}
