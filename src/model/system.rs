//! The coupled wagon–track system, Eq. (25): DOF map, loads, internal forces,
//! energy, and the contact geometry at the moving wheels.
//!
//! Global state vector: `[vehicle (n_v) | rail W_1..W_Nc | rail U_1..U_Nc | bed]`.
//! The vehicle and the track are linear; they couple only through the Hertz
//! forces at the wheels, which act on the wheel DOFs (upward) and on the rail
//! modes through `sin(k_h x_j(t))` (downward).

use super::contact::Hertz;
use super::foundation::TrackBed;
use super::irregularity::Excitation;
use super::rail::ModalRail;
use super::wagon::Vehicle;

/// The linear track: modal rail on discrete pads over the bed layers.
#[derive(Debug, Clone)]
pub struct Track {
    pub rail: ModalRail,
    pub bed: TrackBed,
    /// Sleeper (rail seat) positions x_i (m).
    pub sleeper_positions: Vec<f64>,
    /// Pad + fastener stiffness per sleeper (N/m).
    pub pad_stiffness: Vec<f64>,
    /// Pad + fastener damping per sleeper (N·s/m).
    pub pad_damping: Vec<f64>,
    /// Mode shapes at the sleepers, column-major `N_c × N_s`: `S[h,i] = sin(k_h x_i)`.
    pub shapes_at_sleepers: Vec<f64>,
    /// Gravity load on the track DOFs (N): rail self-weight on W, bed weights.
    pub gravity_load: Vec<f64>,
}

impl Track {
    pub fn new(
        rail: ModalRail,
        bed: TrackBed,
        sleeper_positions: Vec<f64>,
        pad_stiffness: f64,
        pad_damping: f64,
        gravity: f64,
    ) -> Self {
        let nc = rail.n_modes();
        let ns = sleeper_positions.len();
        let mut shapes = vec![0.0; nc * ns];
        for (i, &x) in sleeper_positions.iter().enumerate() {
            rail.deflection_shapes(x, &mut shapes[i * nc..(i + 1) * nc]);
        }
        let mut gravity_load = vec![0.0; 2 * nc + bed.n_dofs()];
        let rail_weight = rail.uniform_load(rail.section.mass_per_length * gravity);
        gravity_load[..nc].copy_from_slice(&rail_weight);
        for (k, m) in bed.mass.iter().enumerate() {
            gravity_load[2 * nc + k] = m * gravity;
        }
        Track {
            rail,
            bed,
            pad_stiffness: vec![pad_stiffness; ns],
            pad_damping: vec![pad_damping; ns],
            sleeper_positions,
            shapes_at_sleepers: shapes,
            gravity_load,
        }
    }

    pub fn n_modes(&self) -> usize {
        self.rail.n_modes()
    }
    pub fn n_sleepers(&self) -> usize {
        self.sleeper_positions.len()
    }
    pub fn n_dofs(&self) -> usize {
        2 * self.n_modes() + self.bed.n_dofs()
    }
    /// Offset of the bed DOFs in the track vector.
    pub fn bed_offset(&self) -> usize {
        2 * self.n_modes()
    }
    /// Track-vector index of the sleeper DOF of sleeper i.
    pub fn sleeper_index(&self, i: usize) -> usize {
        self.bed_offset() + self.bed.sleeper_dof(i)
    }
    /// Mode shapes at sleeper i (length N_c).
    pub fn shapes_at(&self, i: usize) -> &[f64] {
        let nc = self.n_modes();
        &self.shapes_at_sleepers[i * nc..(i + 1) * nc]
    }

    /// Diagonal of the track mass matrix.
    pub fn mass_diagonal(&self) -> Vec<f64> {
        let nc = self.n_modes();
        let mut m = vec![self.rail.mass_w; nc];
        m.extend(std::iter::repeat_n(self.rail.mass_u, nc));
        m.extend_from_slice(&self.bed.mass);
        m
    }

    /// Rail deflection (m) at x for track state `xt`: `Σ sin(k_h x) W_h`,
    /// given precomputed shapes.
    pub fn rail_deflection(&self, shapes: &[f64], xt: &[f64]) -> f64 {
        dot(shapes, &xt[..self.n_modes()])
    }

    /// Pad compressions `Sᵀ W − w_s` (m) for track state `xt`, into `out`.
    pub fn pad_compressions(&self, xt: &[f64], out: &mut [f64]) {
        let nc = self.n_modes();
        for (i, o) in out.iter_mut().enumerate() {
            *o = dot(self.shapes_at(i), &xt[..nc]) - xt[self.sleeper_index(i)];
        }
    }

    /// Internal force `K x + C v` of the track (N), accumulated into `out`.
    pub fn internal_force(&self, xt: &[f64], vt: &[f64], out: &mut [f64]) {
        self.internal_force_without_pads(xt, vt, out);
        let mut dx = vec![0.0; self.n_sleepers()];
        let mut dv = vec![0.0; self.n_sleepers()];
        self.pad_compressions(xt, &mut dx);
        self.pad_compressions(vt, &mut dv);
        let f: Vec<f64> = (0..self.n_sleepers())
            .map(|i| self.pad_stiffness[i] * dx[i] + self.pad_damping[i] * dv[i])
            .collect();
        self.add_pad_forces(&f, out);
    }

    /// Add the track forces of pad forces `f` (N, compression positive):
    /// `+f_i sin(k_h x_i)` on W_h, `−f_i` on sleeper i.
    pub fn add_pad_forces(&self, f: &[f64], out: &mut [f64]) {
        let nc = self.n_modes();
        for (i, fi) in f.iter().enumerate() {
            for (o, s) in out[..nc].iter_mut().zip(self.shapes_at(i)) {
                *o += fi * s;
            }
            out[self.sleeper_index(i)] -= fi;
        }
    }

    /// `K₀ x + C₀ v` without the pads: rail mode blocks and bed elements.
    pub fn internal_force_without_pads(&self, xt: &[f64], vt: &[f64], out: &mut [f64]) {
        let nc = self.n_modes();
        let (w, rest) = xt.split_at(nc);
        let u = &rest[..nc];
        let (ow, orest) = out.split_at_mut(nc);
        let ou = &mut orest[..nc];
        for ((((s, w), u), ow), ou) in self
            .rail
            .stiffness
            .iter()
            .zip(w)
            .zip(u)
            .zip(ow.iter_mut())
            .zip(ou.iter_mut())
        {
            *ow += s.k_ww * w + s.k_wu * u;
            *ou += s.k_wu * w + s.k_uu * u;
        }
        let off = self.bed_offset();
        let (xb, vb, ob) = (&xt[off..], &vt[off..], &mut out[off..]);
        for e in &self.bed.elements {
            match e.b {
                Some(b) => {
                    let f = e.stiffness * (xb[e.a] - xb[b]) + e.damping * (vb[e.a] - vb[b]);
                    ob[e.a] += f;
                    ob[b] -= f;
                }
                None => ob[e.a] += e.stiffness * xb[e.a] + e.damping * vb[e.a],
            }
        }
    }

    /// Strain energy `½ xᵀ K x` of the track (J).
    pub fn strain_energy(&self, xt: &[f64]) -> f64 {
        let mut f = vec![0.0; xt.len()];
        let zero = vec![0.0; xt.len()];
        self.internal_force(xt, &zero, &mut f);
        0.5 * dot(&f, xt)
    }
}

/// The complete wagon–track system with its contact and excitation.
#[derive(Debug)]
pub struct System {
    pub vehicle: Vehicle,
    pub track: Track,
    pub hertz: Hertz,
    pub excitation: Excitation,
    /// Running speed V (m/s).
    pub speed: f64,
    /// Position of the vehicle reference point at t = 0 (m).
    pub start_position: f64,
    /// Gravity (m/s²).
    pub gravity: f64,
}

impl System {
    pub fn n_dofs(&self) -> usize {
        self.vehicle.n_dofs() + self.track.n_dofs()
    }
    pub fn n_wheels(&self) -> usize {
        self.vehicle.n_wheels()
    }
    /// Position of wheel j at time t: `x_j(t) = x_0 + ξ_j + V t` (m).
    pub fn wheel_position(&self, j: usize, t: f64) -> f64 {
        self.start_position + self.vehicle.wheel_offsets[j] + self.speed * t
    }
    /// Depth of the irregularity under wheel j at time t (m).
    pub fn irregularity(&self, j: usize, t: f64) -> f64 {
        self.excitation
            .depth(j, self.wheel_position(j, t), self.speed * t)
    }
    /// Contact compression of wheel j: `w_w − w_r(x_j) − w_d` (m), Eq. (5).
    pub fn compression(&self, j: usize, xv: &[f64], xt: &[f64], shapes: &[f64], depth: f64) -> f64 {
        xv[self.vehicle.wheel_dofs[j]] - self.track.rail_deflection(shapes, xt) - depth
    }

    /// Total mechanical energy (J): kinetic + strain + Hertz − work of gravity.
    /// Conserved when all damping is zero and the defects are static.
    pub fn energy(&self, t: f64, xv: &[f64], vv: &[f64], xt: &[f64], vt: &[f64]) -> f64 {
        let mv = &self.vehicle.mass;
        let mt = self.track.mass_diagonal();
        let kinetic = 0.5 * vv.iter().zip(mv).map(|(v, m)| m * v * v).sum::<f64>()
            + 0.5 * vt.iter().zip(&mt).map(|(v, m)| m * v * v).sum::<f64>();
        let xvn = nalgebra::DVector::from_column_slice(xv);
        let strain = 0.5 * (xvn.transpose() * &self.vehicle.stiffness * &xvn)[(0, 0)]
            + self.track.strain_energy(xt);
        let gravity = dot(self.vehicle.load.as_slice(), xv) + dot(&self.track.gravity_load, xt);
        let mut shapes = vec![0.0; self.track.n_modes()];
        let mut hertz = 0.0;
        for j in 0..self.n_wheels() {
            self.track
                .rail
                .deflection_shapes(self.wheel_position(j, t), &mut shapes);
            let d = self.compression(j, xv, xt, &shapes, self.irregularity(j, t));
            hertz += self.hertz.energy(d);
        }
        kinetic + strain + hertz - gravity
    }
}

/// Dot product with eight independent partial sums (vectorisable and not
/// bound by the latency of one long addition chain).
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let ca = a.chunks_exact(8);
    let cb = b.chunks_exact(8);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[4]) + (acc[1] + acc[5]) + (acc[2] + acc[6]) + (acc[3] + acc[7]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}
