//! The bed of every sleeper assembled: elements, per-support properties,
//! the banded mass, stiffness and damping ([`TrackBed`]).

use super::pyramid::series;

/// A massless spring-damper on bed DOFs: between `a` and `b`, or between `a`
/// and fixed ground when `b` is `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedElement {
    /// Upper bed DOF of the element (index into the bed).
    pub a: usize,
    /// Lower bed DOF; `None`: ground.
    pub b: Option<usize>,
    /// Stiffness (N/m).
    pub stiffness: f64,
    /// Damping (N·s/m).
    pub damping: f64,
}

/// Properties of one support: one rail seat's pad, sleeper and bed column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportProperties {
    /// Pad + fastener stiffness in parallel (N/m).
    pub pad_stiffness: f64,
    /// Pad + fastener damping in parallel (N·s/m).
    pub pad_damping: f64,
    /// Sleeper mass (kg), per rail seat.
    pub sleeper_mass: f64,
    /// The layers below the sleeper.
    pub layers: LayerProperties,
}

impl SupportProperties {
    /// Whether nothing holds this support's sleeper up (a hanging sleeper:
    /// the element below it has neither stiffness nor damping).
    pub fn is_hanging(&self) -> bool {
        match self.layers {
            LayerProperties::Two { stiffness, damping } => stiffness == 0.0 && damping == 0.0,
            LayerProperties::Four {
                sleeper_stiffness,
                sleeper_damping,
                ..
            } => sleeper_stiffness == 0.0 && sleeper_damping == 0.0,
        }
    }

    /// The ballast layer's shear coupling to a neighbour, `factor × (K_bl, C_bl)`
    /// (Eq. 13); zero with two layers.
    pub fn ballast_shear(&self) -> (f64, f64) {
        match self.layers {
            LayerProperties::Four {
                shear_factor: f,
                ballast_stiffness: k,
                ballast_damping: c,
                ..
            } if f > 0.0 => (f * k, f * c),
            _ => (0.0, 0.0),
        }
    }

    /// The subballast layer's shear coupling, `factor × (K_sb, C_sb)` (Eq. 14).
    pub fn subballast_shear(&self) -> (f64, f64) {
        match self.layers {
            LayerProperties::Four {
                subballast_shear_factor: f,
                subballast_stiffness: k,
                subballast_damping: c,
                ..
            } if f > 0.0 => (f * k, f * c),
            _ => (0.0, 0.0),
        }
    }

    /// Remove the element below the sleeper (a hanging sleeper: its mass
    /// and pad stay).
    pub fn hang(&mut self) {
        match &mut self.layers {
            LayerProperties::Two { stiffness, damping } => (*stiffness, *damping) = (0.0, 0.0),
            LayerProperties::Four {
                sleeper_stiffness,
                sleeper_damping,
                ..
            } => (*sleeper_stiffness, *sleeper_damping) = (0.0, 0.0),
        }
    }

    /// Stiffness (N/m) and damping (N·s/m) of the element below the
    /// sleeper: the sleeper element and the ballast block in series
    /// (Eq. 12), or the two-layer support.
    pub fn sleeper_element(&self) -> (f64, f64) {
        match self.layers {
            LayerProperties::Two { stiffness, damping } => (stiffness, damping),
            LayerProperties::Four {
                sleeper_stiffness,
                sleeper_damping,
                ballast_stiffness,
                ballast_damping,
                ..
            } => (
                series(sleeper_stiffness, ballast_stiffness),
                series(sleeper_damping, ballast_damping),
            ),
        }
    }

    /// The softest spring between rail and ground, with the scenario keys
    /// it comes from: (name, stiffness N/m, keys). Named by messages about
    /// a track that sags too far.
    pub fn softest_spring(&self) -> (&'static str, f64, &'static str) {
        let mut springs = vec![(
            "rail pad and fastener",
            self.pad_stiffness,
            "pad.stiffness_n_per_m + fastener.stiffness_n_per_m",
        )];
        match self.layers {
            LayerProperties::Two { stiffness, .. } => springs.push((
                "sleeper support",
                stiffness,
                "ballast_support.stiffness_n_per_m (in series with sleeper.stiffness_n_per_m)",
            )),
            LayerProperties::Four {
                sleeper_stiffness,
                ballast_stiffness,
                subballast_stiffness,
                subgrade_stiffness,
                ..
            } => springs.extend([
                ("sleeper element K_s", sleeper_stiffness, "sleeper.stiffness_n_per_m"),
                (
                    "ballast block K_bl, Eq. (7)",
                    ballast_stiffness,
                    "ballast.youngs_modulus_pa, ballast.height_m, ballast.friction_angle_deg, rail_seat.length_m, rail_seat.width_m",
                ),
                (
                    "subballast block K_sb, Eq. (8)",
                    subballast_stiffness,
                    "subballast.youngs_modulus_pa, subballast.height_m, subballast.friction_angle_deg and the ballast pyramid's base",
                ),
                (
                    "subgrade K_sg, Eq. (11)",
                    subgrade_stiffness,
                    "subgrade.modulus_n_per_m3 and the pyramid's base",
                ),
            ]),
        }
        springs
            .into_iter()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("the pad is always there")
    }
}

/// Below-sleeper properties of one support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LayerProperties {
    /// Two layers: the sleeper on one spring–damper to ground (Example 1).
    Two {
        /// Stiffness of sleeper element and ballast spring in series (N/m).
        stiffness: f64,
        /// Damping of sleeper element and ballast damper in series (N·s/m).
        damping: f64,
    },
    /// Four layers: sleeper, ballast, subballast blocks and subgrade (Eqs. 8–13).
    Four {
        /// Sleeper element K_s (N/m) and C_s (N·s/m).
        sleeper_stiffness: f64,
        /// Sleeper element damping C_s (N·s/m).
        sleeper_damping: f64,
        /// Ballast block mass M_b (kg, Eq. 9).
        ballast_mass: f64,
        /// Ballast stiffness K_b (N/m, Eq. 10).
        ballast_stiffness: f64,
        /// Ballast damping C_b (N·s/m).
        ballast_damping: f64,
        /// Subballast block mass M_sb (kg).
        subballast_mass: f64,
        /// Subballast stiffness K_sb (N/m).
        subballast_stiffness: f64,
        /// Subballast damping C_sb (N·s/m).
        subballast_damping: f64,
        /// Subgrade stiffness K_f (N/m, Eq. 13).
        subgrade_stiffness: f64,
        /// Subgrade damping C_f (N·s/m).
        subgrade_damping: f64,
        /// Ratio of the longitudinal shear coupling to the vertical values (0.3),
        /// for the ballast and for the subballast layer.
        shear_factor: f64,
        /// Shear factor of the subballast layer (1).
        subballast_shear_factor: f64,
    },
}

/// The discrete track bed: masses and massless elements on layer DOFs.
#[derive(Debug, Clone)]
pub struct TrackBed {
    /// Number of sleepers.
    pub n_sleepers: usize,
    /// DOFs per sleeper column (1 for two layers, 3 for four).
    pub layers: usize,
    /// Lumped mass of each bed DOF (kg).
    pub mass: Vec<f64>,
    /// Every spring–damper of the bed.
    pub elements: Vec<BedElement>,
    /// The nominal support: that of every sleeper on a uniform track, the
    /// one the variations were applied to on a non-uniform one.
    pub properties: SupportProperties,
    /// The support of each sleeper.
    pub supports: Vec<SupportProperties>,
}

impl TrackBed {
    /// Assemble Eqs. (12)–(14) (four layers) or their two-layer reduction,
    /// every sleeper on the support `p`. Shear springs join neighbouring
    /// blocks only; the end blocks have one neighbour (the paper's `2 K_j`
    /// at every block would tie the end blocks to a fixed virtual
    /// neighbour; the ends are far from the wheels either way).
    pub fn new(n_sleepers: usize, p: &SupportProperties) -> Self {
        Self::varied(&vec![*p; n_sleepers], p)
    }

    /// The bed of a non-uniform track: sleeper i on `supports[i]` (all of
    /// one layer count), `nominal` the support the variations were applied
    /// to (kept in [`TrackBed::properties`]). Every sleeper has the same
    /// elements (a hanging sleeper's support is an element of zero
    /// stiffness), so the layout is the uniform one. The shear spring
    /// between blocks i and i+1 of a layer is the mean of the two blocks'
    /// `factor × K` (and `factor × C`): Eqs. (13)–(14) give it for identical
    /// neighbours only; the mean is symmetric in the pair and equals the
    /// paper's value when they are the same.
    pub fn varied(supports: &[SupportProperties], nominal: &SupportProperties) -> Self {
        let n_sleepers = supports.len();
        let layers = match nominal.layers {
            LayerProperties::Two { .. } => 1,
            LayerProperties::Four { .. } => 3,
        };
        let mut mass = Vec::with_capacity(layers * n_sleepers);
        let mut elements = Vec::new();
        for (i, p) in supports.iter().enumerate() {
            match p.layers {
                LayerProperties::Two { stiffness, damping } => {
                    mass.push(p.sleeper_mass);
                    elements.push(BedElement {
                        a: i,
                        b: None,
                        stiffness,
                        damping,
                    });
                }
                LayerProperties::Four {
                    sleeper_stiffness,
                    sleeper_damping,
                    ballast_mass,
                    ballast_stiffness,
                    ballast_damping,
                    subballast_mass,
                    subballast_stiffness,
                    subballast_damping,
                    subgrade_stiffness,
                    subgrade_damping,
                    ..
                } => {
                    mass.extend_from_slice(&[p.sleeper_mass, ballast_mass, subballast_mass]);
                    let (s, b, sb) = (3 * i, 3 * i + 1, 3 * i + 2);
                    elements.push(BedElement {
                        a: s,
                        b: Some(b),
                        stiffness: series(sleeper_stiffness, ballast_stiffness),
                        damping: series(sleeper_damping, ballast_damping),
                    });
                    elements.push(BedElement {
                        a: b,
                        b: Some(sb),
                        stiffness: subballast_stiffness,
                        damping: subballast_damping,
                    });
                    elements.push(BedElement {
                        a: sb,
                        b: None,
                        stiffness: subgrade_stiffness,
                        damping: subgrade_damping,
                    });
                    // Shear springs to the next sleeper's block of the same layer.
                    if let Some(next) = supports.get(i + 1) {
                        for (dof, (k0, c0), (k1, c1)) in [
                            (b, p.ballast_shear(), next.ballast_shear()),
                            (sb, p.subballast_shear(), next.subballast_shear()),
                        ] {
                            if k0 > 0.0 || k1 > 0.0 || c0 > 0.0 || c1 > 0.0 {
                                elements.push(BedElement {
                                    a: dof,
                                    b: Some(dof + 3),
                                    stiffness: 0.5 * (k0 + k1),
                                    damping: 0.5 * (c0 + c1),
                                });
                            }
                        }
                    }
                }
            }
        }
        TrackBed {
            n_sleepers,
            layers,
            mass,
            elements,
            properties: *nominal,
            supports: supports.to_vec(),
        }
    }

    /// Number of bed DOFs.
    pub fn n_dofs(&self) -> usize {
        self.mass.len()
    }

    /// Lower band (half-bandwidth = `layers`, row-wise, `(i, j)` at
    /// `i (p+1) + j + p − i`) of `Σ mass(m_k) e_k e_kᵀ + Σ element(e) g gᵀ`,
    /// e.g. `c_m M + c_c C + c_k K` (real) or `K + iωC − ω²M` (complex).
    pub fn band<T>(&self, mass: impl Fn(f64) -> T, element: impl Fn(&BedElement) -> T) -> Vec<T>
    where
        T: Copy + Default + std::ops::AddAssign + std::ops::SubAssign,
    {
        let p = self.layers;
        let idx = |i: usize, j: usize| i * (p + 1) + (j + p - i);
        let mut band = vec![T::default(); self.n_dofs() * (p + 1)];
        for (k, m) in self.mass.iter().enumerate() {
            band[idx(k, k)] += mass(*m);
        }
        for e in &self.elements {
            let v = element(e);
            band[idx(e.a, e.a)] += v;
            if let Some(b) = e.b {
                band[idx(b, b)] += v;
                let (i, j) = if b > e.a { (b, e.a) } else { (e.a, b) };
                band[idx(i, j)] -= v;
            }
        }
        band
    }

    /// Index of the sleeper DOF of sleeper i.
    pub fn sleeper_dof(&self, i: usize) -> usize {
        i * self.layers
    }

    /// Static stiffness (N/m) of one support column below the rail with all
    /// springs in series (pad excluded): sleeper element, ballast, subballast,
    /// subgrade (four layers) or the single support spring (two layers).
    pub fn series_stiffness(p: &SupportProperties) -> f64 {
        match p.layers {
            LayerProperties::Two { stiffness, .. } => stiffness,
            LayerProperties::Four {
                sleeper_stiffness,
                ballast_stiffness,
                subballast_stiffness,
                subgrade_stiffness,
                ..
            } => {
                1.0 / (1.0 / sleeper_stiffness
                    + 1.0 / ballast_stiffness
                    + 1.0 / subballast_stiffness
                    + 1.0 / subgrade_stiffness)
            }
        }
    }
}
