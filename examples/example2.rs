//! The paper's Example 2 (Newton & Clark 1979: a 150 mm × 2.15 mm rail
//! indentation at 117 km/h, Table 4) built in Rust, without a scenario file,
//! and run with a stop condition and a custom observer.
//!
//! `cargo run --release --example example2`

use trackdyn::model::contact::ContactSpec;
use trackdyn::model::excitation::ExcitationSpec;
use trackdyn::model::foundation::{
    BallastSpec, ElementSpec, Layers, RailSeatSpec, SleeperSpec, SubballastSpec, SubgradeSpec,
    SupportSpec,
};
use trackdyn::model::rail::RailSpec;
use trackdyn::model::track::TrackSpec;
use trackdyn::model::wagon::WagonSpec;
use trackdyn::model::ModelSpec;
use trackdyn::simulation::{Plan, RunRequest, RunSettings, Simulation};
use trackdyn::solver::newmark::NewmarkParams;
use trackdyn::solver::observe::{Control, StepView};

/// Table 4 of the paper with the documented assumptions of
/// `analyses/newton-clark-1979.toml` (wheelset 1000 kg, densities, subgrade
/// damping), the indentation at the track centre.
pub fn example2_model() -> ModelSpec {
    ModelSpec {
        wagon: Some(WagonSpec {
            body_mass_kg: 58400.0,
            body_pitch_inertia_kg_m2: 617282.0,
            bogie_mass_kg: 3600.0,
            bogie_pitch_inertia_kg_m2: 1801.0,
            wheelset_mass_kg: 1000.0,
            secondary_stiffness_n_per_m: 2.555e6,
            secondary_damping_n_s_per_m: 30e3,
            primary_stiffness_n_per_m: 6.5e6,
            primary_damping_n_s_per_m: 10e3,
            bogie_centre_distance_m: 10.36,
            wheelset_base_m: 1.675,
            wheel_radius_m: 0.5,
            rail_share: 0.5,
            // The footnote of Table 4: "body mass adjusted to have a static
            // wheel force of 82 kN".
            static_wheel_load_n: Some(82_000.0),
        }),
        single_wheel: None,
        vehicle_types: Default::default(),
        train: Vec::new(),
        track: TrackSpec {
            layers: Layers::Four,
            sleepers: Some(100),
            sleeper_spacing_m: 0.79,
            rail_modes: None,
            modes_per_bay: 3.0,
            end_margin_m: None,
            window: false,
            variations: Vec::new(),
            fields: Vec::new(),
        },
        rail: RailSpec {
            mass_per_length_kg_per_m: 56.0,
            area_m2: 7.17e-3,
            youngs_modulus_pa: 2.07e11,
            shear_modulus_pa: 8.1e10,
            second_moment_m4: 2.35e-5,
            shear_coefficient: 0.34,
            poisson_ratio: 0.27,
            profile_radius_m: 0.30,
        },
        support: SupportSpec {
            pad: ElementSpec {
                stiffness_n_per_m: 200e6,
                damping_n_s_per_m: 70e3,
            },
            fastener: ElementSpec {
                stiffness_n_per_m: 1e6,
                damping_n_s_per_m: 0.4e3,
            },
            sleeper: SleeperSpec {
                mass_kg: 50.0,
                stiffness_n_per_m: Some(79e6),
                damping_n_s_per_m: Some(50e3),
            },
            ballast: Some(BallastSpec {
                youngs_modulus_pa: 130e6,
                height_m: 0.30,
                density_kg_per_m3: 1800.0,
                friction_angle_deg: 20.0,
                damping_ratio: 0.4,
                shear_factor: 0.3,
            }),
            subballast: Some(SubballastSpec {
                youngs_modulus_pa: 200e6,
                height_m: 0.15,
                density_kg_per_m3: 2000.0,
                friction_angle_deg: 35.0,
                damping_ratio: 0.4,
                shear_factor: 0.3,
            }),
            subgrade: Some(SubgradeSpec {
                modulus_n_per_m3: 65e6,
                damping_n_s_per_m: 31.15e3,
            }),
            ballast_support: None,
            rail_seat: RailSeatSpec {
                length_m: 0.18,
                width_m: 0.164,
            },
        },
        contact: ContactSpec {
            hertz_constant_n_per_m1_5: Some(1.0e11),
            wheel_profile_radius_m: None,
        },
        excitations: vec![ExcitationSpec::RailIndentation {
            position_m: None,
            position_at: Default::default(),
            length_m: 0.150,
            depth_m: 2.15e-3,
        }],
    }
}

/// The run of `analyses/newton-clark-1979.toml`: 117 km/h for 0.45 s (all
/// four wheels pass the indentation) at Δt = 2e-5 s, planned by the
/// library's planner as the scenario file is: the leading wheel 0.05 s of
/// travel before the indentation, the sleeper nearest it monitored.
pub fn example2() -> trackdyn::Result<Simulation> {
    let spec = example2_model();
    let run = RunRequest {
        duration_s: Some(0.45),
        ..RunRequest::at_speed(117.0 / 3.6)
    };
    let plan = Plan::new(&spec, &run);
    let system = spec.build(&plan.operation)?;
    let dt = 2e-5;
    Ok(Simulation {
        title: "Newton & Clark (1979)".into(),
        subtitle: "117 km/h, rail indentation 150 mm x 2.15 mm".into(),
        system,
        settings: RunSettings {
            newmark: NewmarkParams {
                dt,
                ..NewmarkParams::default()
            },
            steps: plan.steps(dt),
            record_every: 5,
            anti_alias: false,
            monitor_sleeper: plan.monitor_sleeper,
            window: None,
            // P1/P2 windows and filter from the model's P2 mode.
            impacts: Default::default(),
            settle_s: None,
            sleeper_loads: None,
        },
    })
}

#[allow(dead_code)]
fn main() -> trackdyn::Result<()> {
    let sim = example2()?;
    // An observer of our own: the largest rail deflection under the leading
    // wheel, and a stop once every wheel has passed the indentation.
    let mut max_rail = 0.0f64;
    let mut watch = |v: &StepView<'_>| {
        max_rail = max_rail.max(v.rail_under_wheels()[3]);
        if v.time() > 0.45 {
            Control::Stop
        } else {
            Control::Continue
        }
    };
    let out = sim.run(&mut [&mut watch])?;
    let s = &out.summary;
    println!("{} — {}", s.title, s.subtitle);
    for j in 0..4 {
        println!(
            "wheel {}: peak {:.1} kN = {:.3} x static, contact lost {:.2} ms",
            j + 1,
            s.max_contact_force_n[j] / 1e3,
            s.peak_factor[j],
            s.contact_loss_duration_s[j] * 1e3
        );
    }
    println!(
        "largest rail deflection under wheel 4: {:.3} mm",
        max_rail * 1e3
    );
    println!(
        "{} steps in {:.2} s ({:.2} x real time)",
        s.steps, out.timing.wall_time_s, out.timing.real_time_factor
    );
    Ok(())
}
