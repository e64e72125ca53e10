//! # trackdyn
//!
//! Vertical dynamic interaction of a railway wagon and a ballasted track, after
//! Sun & Dhanasekar (2002): a 10-DOF wagon on a four-layer track (modal
//! Timoshenko rail on discrete pads, sleepers, pyramid ballast and subballast
//! blocks with shear coupling, subgrade), coupled by nonlinear Hertz contact
//! and integrated by Newmark-β; eigenanalysis and receptances of the same
//! model.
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
//! ## A run from Rust code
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

pub use error::{Error, Result};
