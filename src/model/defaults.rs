//! Documented defaults of the model parameters that the paper does not give
//! or that a scenario may leave out (user guide, "Assumptions"). Each value is
//! one named constant; the `fn`s exist because serde's `default = "..."`
//! needs a function path.

/// Wheelset mass (kg); not in Tables 4–6: 500 kg per wheel as Table 3.
pub const WHEELSET_MASS_KG: f64 = 1000.0;
/// Share of body, bogie and wheelset masses carried by the modelled rail.
pub const RAIL_SHARE: f64 = 0.5;
/// Wheel rolling radius (m) of the single-wheel model (not used when C_H is given).
pub const WHEEL_RADIUS_M: f64 = 0.5;
/// Number of sleepers of the modelled track (the paper's 100).
pub const SLEEPERS: usize = 100;
/// Rail modes per sleeper bay: N_c = modes_per_bay × N_s (user guide, "Convergence").
pub const MODES_PER_BAY: f64 = 3.0;
/// Smallest distance of a wheel from a rail end, in sleeper bays.
pub const END_MARGIN_BAYS: f64 = 10.0;
/// Poisson's ratio of wheel and rail steel, Eq. (6).
pub const POISSON_RATIO: f64 = 0.27;
/// Rail-head transverse profile radius R_t (m), Eq. (6).
pub const RAIL_PROFILE_RADIUS_M: f64 = 0.3;
/// In-place bulk density of ballast (kg/m³); not in the paper.
pub const BALLAST_DENSITY_KG_PER_M3: f64 = 1800.0;
/// Density of subballast (kg/m³); not in the paper.
pub const SUBBALLAST_DENSITY_KG_PER_M3: f64 = 2000.0;
/// Load-spreading angle of the ballast pyramid (°), the paper's θ_b.
pub const BALLAST_ANGLE_DEG: f64 = 20.0;
/// Load-spreading angle of the subballast pyramid (°), the paper's θ_sb.
pub const SUBBALLAST_ANGLE_DEG: f64 = 35.0;
/// Damping of ballast and subballast blocks as a ratio of critical (40 %).
pub const LAYER_DAMPING_RATIO: f64 = 0.4;
/// Shear coupling between neighbouring blocks relative to the vertical values.
pub const SHEAR_FACTOR: f64 = 0.3;
/// Subgrade damping per rail seat (N·s/m), Zhai's typical value.
pub const SUBGRADE_DAMPING_N_S_PER_M: f64 = 31.15e3;
/// Effective rail-seat support length L_s (m) and width B_s (m) under one rail.
pub const SEAT_LENGTH_M: f64 = 0.18;
/// Width of the rail seat along the rail (m).
pub const SEAT_WIDTH_M: f64 = 0.164;
/// Length of each ramp of a dipped joint modelled as geometry (m).
pub const RAMP_LENGTH_M: f64 = 0.5;
/// Length of the cosine bump of a raised weld modelled as geometry (m).
pub const WELD_LENGTH_M: f64 = 0.1;

/// Seed of random profiles.
pub const SEED: u64 = 1;
/// Cosines of the direct-sum profile generation.
pub const COSINES: usize = 1000;

macro_rules! default_fns {
    ($($name:ident: $t:ty = $value:expr;)*) => {
        $(pub(crate) fn $name() -> $t { $value })*
    };
}

default_fns! {
    wheelset_mass_kg: f64 = WHEELSET_MASS_KG;
    rail_share: f64 = RAIL_SHARE;
    wheel_radius_m: f64 = WHEEL_RADIUS_M;
    modes_per_bay: f64 = MODES_PER_BAY;
    poisson_ratio: f64 = POISSON_RATIO;
    rail_profile_radius_m: f64 = RAIL_PROFILE_RADIUS_M;
    ballast_density: f64 = BALLAST_DENSITY_KG_PER_M3;
    subballast_density: f64 = SUBBALLAST_DENSITY_KG_PER_M3;
    ballast_angle: f64 = BALLAST_ANGLE_DEG;
    subballast_angle: f64 = SUBBALLAST_ANGLE_DEG;
    layer_damping_ratio: f64 = LAYER_DAMPING_RATIO;
    shear_factor: f64 = SHEAR_FACTOR;
    subgrade_damping: f64 = SUBGRADE_DAMPING_N_S_PER_M;
    seat_length: f64 = SEAT_LENGTH_M;
    seat_width: f64 = SEAT_WIDTH_M;
    ramp_length: f64 = RAMP_LENGTH_M;
    weld_length: f64 = WELD_LENGTH_M;
    seed: u64 = SEED;
    cosines: usize = COSINES;
}
