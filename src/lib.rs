//! # trackdyn
//!
//! Vertical dynamic interaction of a railway wagon and a ballasted track, after
//! Sun & Dhanasekar (2002): a 10-DOF wagon on a four-layer track (modal
//! Timoshenko rail on discrete pads, sleepers, pyramid ballast and subballast
//! blocks with shear coupling, subgrade), coupled by nonlinear Hertz contact
//! and integrated by Newmark-β; eigenanalysis and receptances of the same
//! model.
//!
//! The front page is organised by task; each section has a doctest that
//! runs. The user guide (`docs/`, an mdBook) has the worked studies, the
//! theory and the validation; `ARCHITECTURE.md` the layers.
//!
//! | task | where |
//! |---|---|
//! | [load a scenario and run it](#load-a-scenario-and-run-it) | [`Scenario`], [`Simulation`] |
//! | [read results](#read-results) | [`RunOutput`], [`results`] |
//! | [build a model in Rust](#build-a-model-in-rust) | [`ModelSpec`], [`model`] |
//! | [natural frequencies and modes](#natural-frequencies-and-modes) | [`ModalAnalysis`] |
//! | [receptance](#receptance) | [`ReceptanceAnalysis`] |
//! | [spectra](#spectra) | [`signal::spectrum`], [`analysis::response_spectra`] |
//! | [random roughness](#random-roughness) | [`model::excitation::profile::Generation`] |
//! | [impact forces P1 and P2](#impact-forces-p1-and-p2) | [`analysis::impact`] |
//! | [sweeps and Monte Carlo](#sweeps-and-monte-carlo) | [`batch`], [`jobs`] |
//! | [commands as library calls](#commands-as-library-calls) | [`jobs`] |
//!
//! Units are SI throughout (m, s, kg, N, rad, Hz); names carry them
//! (`speed_m_per_s`, `max_contact_force_n`). Equation numbers refer to Sun
//! & Dhanasekar (2002).
//!
//! ## Load a scenario and run it
//!
//! A scenario is a TOML file (`analyses/*.toml`, keys in `trackdyn schema`);
//! overrides are `key=value` strings, as `--set` takes them.
//!
//! ```
//! use std::path::Path;
//! use trackdyn::Scenario;
//!
//! // The paper's Example 1 (one wheel, two-layer track), shortened.
//! let sc = Scenario::load(
//!     Path::new("analyses/dong-1994.toml"),
//!     &["run.duration_s=0.05".into()],
//! )?;
//! let sim = sc.build()?; // validated once, statics solved, nothing can fail on bad input after
//! let out = sim.run(&mut [])?; // observers (progress, stop) go in the slice
//! assert!(out.summary.steps > 0);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Read results
//!
//! The history holds every recorded channel by its CSV column name; the
//! summary what `summary.json` holds.
//!
//! ```
//! # use std::path::Path;
//! # let sc = trackdyn::Scenario::load(Path::new("analyses/dong-1994.toml"), &["run.duration_s=0.05".into()])?;
//! # let out = sc.build()?.run(&mut [])?;
//! let force = out.history.column("contact_force_n_w1").expect("a recorded column");
//! let dt = out.history.sample_interval_s; // time between rows (s)
//! assert!(dt > 0.0);
//! let static_load = out.summary.static_wheel_load_n[0]; // 82 kN (Table 3)
//! let mean = force.iter().sum::<f64>() / force.len() as f64;
//! assert!((mean / static_load - 1.0).abs() < 0.1);
//! println!("largest {:.1} kN", out.summary.max_contact_force_n[0] / 1e3);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Natural frequencies and modes
//!
//! The linearised coupled system (contact springs at the static load),
//! its undamped modes labelled by what moves.
//!
//! ```
//! # use std::path::Path;
//! use trackdyn::ModalAnalysis;
//! let sc = trackdyn::Scenario::load(Path::new("analyses/dong-1994.toml"), &["track.sleepers=40".into(), "run.duration_s=0.01".into()])?;
//! let sim = sc.build()?;
//! let modal = ModalAnalysis::compute(&sim.system, 1500.0, false)?;
//! let pp = modal.info.iter().find(|m| m.label.starts_with("pinned-pinned")).expect("a pinned-pinned mode");
//! // The rail's mode with nodes at the sleepers, against the Timoshenko
//! // formula for a 0.79 m span (about 700 Hz).
//! let formula = trackdyn::model::rail::pinned_pinned_frequency_hz(sim.system.track.rail.section, 0.79);
//! assert!((pp.frequency_hz / formula - 1.0).abs() < 0.05, "{} against {formula}", pp.frequency_hz);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Receptance
//!
//! Track and coupled receptances on a log grid `(f_min, f_max, points)`.
//!
//! ```
//! # use std::path::Path;
//! use trackdyn::ReceptanceAnalysis;
//! let sc = trackdyn::Scenario::load(Path::new("analyses/dong-1994.toml"), &["track.sleepers=40".into(), "run.duration_s=0.01".into()])?;
//! let sim = sc.build()?;
//! let r = ReceptanceAnalysis::compute(&sim.system, (20.0, 2000.0, 60))?;
//! let (name, h) = &r.series[0];
//! assert_eq!(h.len(), r.freqs.len());
//! println!("{name}: |H(20 Hz)| = {:.3e} m/N", h[0].norm());
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Spectra
//!
//! Welch PSDs with scipy's conventions (one-sided density, Hann, 50 %
//! overlap), one-third-octave bands and named peaks; `jobs::spectrum` runs
//! the whole `trackdyn spectrum` pipeline, with the frequency-domain
//! prediction.
//!
//! ```
//! use trackdyn::signal::spectrum::{welch, WelchParams};
//! // A 50 Hz sine of amplitude 1 sampled at 1 kHz: its power, 1/2, in the PSD.
//! let fs = 1000.0;
//! let x: Vec<f64> = (0..8192).map(|i| (2.0 * std::f64::consts::PI * 50.0 * i as f64 / fs).sin()).collect();
//! let psd = welch(&x, fs, &WelchParams::new(1024))?;
//! assert!((psd.power_between(40.0, 60.0) - 0.5).abs() < 0.01);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Random roughness
//!
//! Profiles from standard spectra (FRA, German, ISO 3095, tables), whose
//! variance matches the spectrum's integral over the band.
//!
//! ```
//! use trackdyn::model::excitation::profile::{Generation, Method};
//! use trackdyn::model::excitation::roughness::Spectrum;
//! let g = Generation {
//!     spectrum: Spectrum::Fra { class: 4 },
//!     min_wavelength_m: 1.5,
//!     max_wavelength_m: 30.0,
//!     spacing_m: 0.05,
//!     length_m: 2000.0,
//!     start_m: 0.0,
//!     seed: 1,
//!     stream: 0,
//!     method: Method::Fft,
//!     cosines: 0,
//!     random_amplitudes: false,
//! };
//! g.validate("roughness")?;
//! let p = g.generate();
//! let var = p.depth.iter().map(|z| z * z).sum::<f64>() / p.depth.len() as f64;
//! let target = Spectrum::Fra { class: 4 }.variance(1.5, 30.0);
//! assert!((var / target - 1.0).abs() < 0.1);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Impact forces P1 and P2
//!
//! Every defect a wheel passes gives an [`analysis::impact::Impact`] in the
//! summary: P1 from the raw force, P2 from the force low-passed below the
//! P1 mode, read after the P1 pulse.
//!
//! ```
//! # use std::path::Path;
//! // The paper's Example 4 (Fermér & Nielsen): a 40 mm wheel flat at 70 km/h.
//! let sc = trackdyn::Scenario::load(Path::new("analyses/fermer-nielsen-1995.toml"), &[])?;
//! let out = sc.build()?.run(&mut [])?;
//! let lead = out.summary.impacts.iter().flat_map(|w| &w.impacts).next().expect("an impact");
//! assert!(lead.p1_n > lead.p2_n && lead.p2_n > 0.0);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Sweeps and Monte Carlo
//!
//! A [`batch::Sweep`] varies one or two keys over a grid and runs every
//! point in parallel, in grid order whatever the thread count; a
//! [`batch::MonteCarlo`] draws realisations of the roughness and of
//! sampled parameters, summarised by [`batch::monte_carlo_stats`].
//!
//! ```
//! use std::path::Path;
//! use trackdyn::batch::{Analysis, Sweep, Vary};
//! let sweep = Sweep {
//!     vary: vec![Vary::parse("pad.stiffness_n_per_m=100e6,400e6")?],
//!     analysis: Analysis::Modes,
//!     set: vec!["track.sleepers=40".into(), "run.duration_s=0.01".into()],
//! };
//! let points = sweep.run(Path::new("analyses/dong-1994.toml"), &|| {})?;
//! assert_eq!(points.len(), 2);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! ## Commands as library calls
//!
//! Every command is a job in [`jobs`] (`Run`, `Modes`, `Receptance`,
//! `Spectrum`, `Sweep`, `MonteCarlo`, `Merge`, `Figures`, `Validate`): an
//! `estimate()` of memory and work before anything is spent, and an
//! `execute()` that returns a typed result and publishes its output folder
//! whole or not at all. The CLI only parses, shows progress and prints.
//!
//! ## Data flow
//!
//! ```text
//! analyses/*.toml ──► scenario ──► model ──► solver ──► results ──► analysis ──► report ──► output / plot
//!  (what to study)    (parse,     (plain    (statics,  (typed      (modes,       (tables,    (atomic
//!                      defaults,   structs,  Newmark,   channels,   receptance,   figures,    directories,
//!                      validate,   validated observers) summaries)  spectra,      provenance) PNG/SVG/CSV/JSON)
//!                      --set)      once)                            impact)
//!                                    ▲
//!                      Rust code ────┘  (build a ModelSpec without TOML)
//! ```
//!
//! The physics ([`model`], [`solver`], [`analysis`]) never touches files;
//! [`scenario`] is one front end that fills the model's parameter structs;
//! [`report`] builds what each command writes; [`output`] publishes whole
//! directories. Errors are one type, [`Error`].
//!
//! ## Build a model in Rust
//!
//! ```
//! use trackdyn::model::contact::ContactSpec;
//! use trackdyn::model::foundation::{ElementSpec, Layers, RailSeatSpec, SleeperSpec, SupportSpec};
//! use trackdyn::model::rail::RailSpec;
//! use trackdyn::model::track::TrackSpec;
//! use trackdyn::model::wagon::SingleWheelSpec;
//! use trackdyn::model::{ModelSpec, Operation};
//! use trackdyn::simulation::{RunSettings, Simulation};
//! use trackdyn::solver::newmark::NewmarkParams;
//!
//! // One 82 kN wheel on a two-layer track (the paper's Example 1, Table 3),
//! // on a short track so that the doctest is quick.
//! let spec = ModelSpec {
//!     wagon: None,
//!     single_wheel: Some(SingleWheelSpec {
//!         wheel_mass_kg: 500.0,
//!         static_wheel_load_n: 82e3,
//!         wheel_radius_m: 0.5,
//!     }),
//!     vehicle_types: Default::default(),
//!     train: Vec::new(),
//!     track: TrackSpec {
//!         layers: Layers::Two,
//!         sleepers: Some(30),
//!         sleeper_spacing_m: 0.79,
//!         rail_modes: None,
//!         modes_per_bay: 4.0,
//!         end_margin_m: None,
//!         window: false,
//!         variations: Vec::new(),
//!         fields: Vec::new(),
//!     },
//!     rail: RailSpec {
//!         mass_per_length_kg_per_m: 56.0,
//!         area_m2: 7.17e-3,
//!         youngs_modulus_pa: 2.07e11,
//!         shear_modulus_pa: 8.1e10,
//!         second_moment_m4: 2.35e-5,
//!         shear_coefficient: 0.34,
//!         poisson_ratio: 0.27,
//!         profile_radius_m: 0.3,
//!     },
//!     support: SupportSpec {
//!         pad: ElementSpec { stiffness_n_per_m: 200e6, damping_n_s_per_m: 21.8e3 },
//!         fastener: ElementSpec::default(),
//!         sleeper: SleeperSpec { mass_kg: 50.0, stiffness_n_per_m: None, damping_n_s_per_m: None },
//!         ballast: None,
//!         subballast: None,
//!         subgrade: None,
//!         ballast_support: Some(ElementSpec { stiffness_n_per_m: 31.6e6, damping_n_s_per_m: 21.8e3 }),
//!         rail_seat: RailSeatSpec::default(),
//!     },
//!     contact: ContactSpec { hertz_constant_n_per_m1_5: Some(1e11), wheel_profile_radius_m: None },
//!     excitations: vec![],
//! };
//! let op = Operation {
//!     speed_m_per_s: 148.0 / 3.6,
//!     start_position_m: 9.0,
//!     gravity_m_per_s2: 9.81,
//!     track_self_weight: true,
//!     track_origin_m: 0.0,
//!     path_m: (9.0, 9.0 + 148.0 / 3.6 * 0.005),
//! };
//! let system = spec.build(&op)?;
//! let sim = Simulation {
//!     title: "one wheel".into(),
//!     subtitle: "148 km/h".into(),
//!     system,
//!     settings: RunSettings {
//!         newmark: NewmarkParams::default(),
//!         steps: 500,
//!         record_every: 10,
//!         anti_alias: false,
//!         monitor_sleeper: 12,
//!         window: None,
//!         // P1/P2 windows and filter from the model's P2 mode.
//!         impacts: Default::default(),
//!         settle_s: None,
//!         sleeper_loads: None,
//!     },
//! };
//! let out = sim.run(&mut [])?;
//! // The wheel carries its static load, to a few per cent, on the sleepers.
//! assert!((out.summary.mean_contact_force_n[0] / 82e3 - 1.0).abs() < 0.05);
//! # Ok::<(), trackdyn::Error>(())
//! ```
//!
//! `examples/example2.rs` builds the paper's full Example 2 in Rust and runs it.

#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]

pub mod analysis;
pub mod batch;
pub mod error;
pub mod jobs;
pub mod model;
pub mod numeric;
pub mod output;
pub mod plot;
pub mod report;
pub mod resources;
pub mod results;
pub mod scenario;
pub mod signal;
pub mod simulation;
pub mod solver;

pub use analysis::modes::ModalAnalysis;
pub use analysis::receptance::ReceptanceAnalysis;
pub use error::{Error, Result};
pub use model::ModelSpec;
pub use scenario::Scenario;
pub use simulation::{RunOutput, RunSettings, Simulation};
