//! Channels: what a history column measures, where, in which unit. The
//! column name (`<quantity>_<unit>[_<wheel>]`, SI) is made here and only here.

use std::fmt;

use crate::solver::observe::{RailShapes, StepView};

/// A layer of the track bed at the monitored sleeper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BedLayer {
    /// The sleeper.
    Sleeper,
    /// The ballast block.
    Ballast,
    /// The subballast block.
    Subballast,
}

impl BedLayer {
    /// The layers in DOF order (a two-layer bed has only the sleeper).
    pub const ALL: [BedLayer; 3] = [BedLayer::Sleeper, BedLayer::Ballast, BedLayer::Subballast];

    /// Index of the layer within a sleeper's bed DOFs.
    pub fn index(self) -> usize {
        self as usize
    }
    /// Name of the layer in column names.
    pub fn name(self) -> &'static str {
        match self {
            BedLayer::Sleeper => "sleeper",
            BedLayer::Ballast => "ballast",
            BedLayer::Subballast => "subballast",
        }
    }
}

/// The physical kind of a signal: its SI unit, the tag of the unit in column
/// names, and the reference of its band levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Time (s).
    Time,
    /// Force (N).
    Force,
    /// Displacement (m).
    Displacement,
    /// Acceleration (m/s²).
    Acceleration,
}

impl Quantity {
    /// SI unit, e.g. "m/s²".
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Time => "s",
            Quantity::Force => "N",
            Quantity::Displacement => "m",
            Quantity::Acceleration => "m/s²",
        }
    }
    /// The unit in column names: `s`, `n`, `m`, `m_per_s2`.
    pub fn tag(self) -> &'static str {
        match self {
            Quantity::Time => "s",
            Quantity::Force => "n",
            Quantity::Displacement => "m",
            Quantity::Acceleration => "m_per_s2",
        }
    }
    /// The unit squared per hertz of a PSD, in column names.
    pub fn psd_tag(self) -> &'static str {
        match self {
            Quantity::Time => "s2_per_hz",
            Quantity::Force => "n2_per_hz",
            Quantity::Displacement => "m2_per_hz",
            Quantity::Acceleration => "m2_per_s4_per_hz",
        }
    }
    /// The PSD unit in words, e.g. "N²/Hz".
    pub fn psd_unit(self) -> &'static str {
        match self {
            Quantity::Time => "s²/Hz",
            Quantity::Force => "N²/Hz",
            Quantity::Displacement => "m²/Hz",
            Quantity::Acceleration => "(m/s²)²/Hz",
        }
    }
    /// Reference of band levels in dB (ISO 1683:2015): force 1 µN,
    /// displacement 1 pm, acceleration 1 µm/s².
    pub fn reference(self) -> f64 {
        match self {
            Quantity::Time => 1.0,
            Quantity::Force => 1e-6,
            Quantity::Displacement => 1e-12,
            Quantity::Acceleration => 1e-6,
        }
    }
    /// The reference in words, e.g. "1 µN".
    pub fn reference_words(self) -> &'static str {
        match self {
            Quantity::Time => "1 s",
            Quantity::Force => "1 µN",
            Quantity::Displacement => "1 pm",
            Quantity::Acceleration => "1 µm/s²",
        }
    }
}

/// A wheel of the vehicle: its index (0-based, from the rear wheel of the
/// rear vehicle to the leading wheel, the last) and its name in column
/// names and legends (`w4` on one vehicle; `v2a4` in a train: vehicle 2
/// from the front, its axle 4, each vehicle's axles numbered as the
/// wagon's, its leading axle the highest). Two wheels are equal when their
/// indices are: a channel built from an index finds the named column.
#[derive(Debug, Clone, Copy)]
pub struct Wheel {
    /// 0-based index into the vehicle's wheels.
    pub index: usize,
    /// The name, without the `_` of a column suffix.
    pub label: &'static str,
}

impl Wheel {
    /// Wheel `index` of `system`, with its vehicle's name for it.
    pub fn of(system: &crate::model::system::System, index: usize) -> Wheel {
        Wheel {
            index,
            label: system.vehicle.wheel_label(index),
        }
    }
}

impl From<usize> for Wheel {
    /// Wheel `index` of a single vehicle, named `w<index+1>`.
    fn from(index: usize) -> Wheel {
        Wheel {
            index,
            label: crate::model::wagon::plain_wheel_label(index),
        }
    }
}

impl PartialEq for Wheel {
    fn eq(&self, other: &Wheel) -> bool {
        self.index == other.index
    }
}
impl Eq for Wheel {}
impl std::hash::Hash for Wheel {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        self.index.hash(h)
    }
}

/// One recorded signal. Wheels are 0-based here and named in names;
/// sleepers are 0-based on the line (the track's channels are those of the
/// run's monitored sleeper, and their names do not carry it: `pad_force_n`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Time (s).
    Time,
    /// Position of the wheel on the line (m).
    WheelPosition {
        /// The wheel.
        wheel: Wheel,
    },
    /// Wheel–rail contact force (N), Eq. (5).
    ContactForce {
        /// The wheel.
        wheel: Wheel,
    },
    /// Wheel displacement, downward (m).
    WheelDisplacement {
        /// The wheel.
        wheel: Wheel,
    },
    /// Wheel acceleration, downward (m/s²).
    WheelAcceleration {
        /// The wheel.
        wheel: Wheel,
    },
    /// Rail deflection under the wheel, downward (m).
    RailDisplacement {
        /// The wheel.
        wheel: Wheel,
    },
    /// Acceleration of the rail section under the wheel, downward (m/s²).
    RailAcceleration {
        /// The wheel.
        wheel: Wheel,
    },
    /// Irregularity under the wheel (m, positive = surface lower).
    Irregularity {
        /// The wheel.
        wheel: Wheel,
    },
    /// Rail deflection above `sleeper` (a fixed section), m.
    RailAboveSleeperDisplacement {
        /// The sleeper (0-based).
        sleeper: usize,
    },
    /// Rail acceleration above `sleeper`, m/s².
    RailAboveSleeperAcceleration {
        /// The sleeper (0-based).
        sleeper: usize,
    },
    /// Displacement of a bed layer at `sleeper`, downward (m).
    BedDisplacement {
        /// The layer.
        layer: BedLayer,
        /// The sleeper (0-based).
        sleeper: usize,
    },
    /// Acceleration of a bed layer at `sleeper`, downward (m/s²).
    BedAcceleration {
        /// The layer.
        layer: BedLayer,
        /// The sleeper (0-based).
        sleeper: usize,
    },
    /// Rail-seat force at `sleeper`: pad and fastener, Eq. (4),
    /// compression positive (N).
    PadForce {
        /// The sleeper (0-based).
        sleeper: usize,
    },
    /// Force in the element below `sleeper` (sleeper element and ballast in
    /// series, Eq. 12; the support of a two-layer track), compression
    /// positive (N).
    SleeperSupportForce {
        /// The sleeper (0-based).
        sleeper: usize,
    },
    /// Force in a suspension element (N, compression positive).
    SuspensionForce {
        /// Name of the element (`primary 1`).
        name: &'static str,
    },
}

impl Channel {
    /// What is measured, without unit or wheel: e.g. `contact_force`.
    pub fn base(&self) -> String {
        match self {
            Channel::Time => "time".into(),
            Channel::WheelPosition { .. } => "wheel_position".into(),
            Channel::ContactForce { .. } => "contact_force".into(),
            Channel::WheelDisplacement { .. } => "wheel_displacement".into(),
            Channel::WheelAcceleration { .. } => "wheel_acceleration".into(),
            Channel::RailDisplacement { .. } => "rail_displacement".into(),
            Channel::RailAcceleration { .. } => "rail_acceleration".into(),
            Channel::Irregularity { .. } => "irregularity".into(),
            Channel::RailAboveSleeperDisplacement { .. } => {
                "rail_above_sleeper_displacement".into()
            }
            Channel::RailAboveSleeperAcceleration { .. } => {
                "rail_above_sleeper_acceleration".into()
            }
            Channel::BedDisplacement { layer, .. } => format!("{}_displacement", layer.name()),
            Channel::BedAcceleration { layer, .. } => format!("{}_acceleration", layer.name()),
            Channel::PadForce { .. } => "pad_force".into(),
            Channel::SleeperSupportForce { .. } => "sleeper_support_force".into(),
            Channel::SuspensionForce { name } => format!("{name}_force"),
        }
    }

    /// The physical kind of the values.
    pub fn quantity(&self) -> Quantity {
        match self {
            Channel::Time => Quantity::Time,
            Channel::ContactForce { .. }
            | Channel::SuspensionForce { .. }
            | Channel::PadForce { .. }
            | Channel::SleeperSupportForce { .. } => Quantity::Force,
            Channel::WheelAcceleration { .. }
            | Channel::RailAcceleration { .. }
            | Channel::RailAboveSleeperAcceleration { .. }
            | Channel::BedAcceleration { .. } => Quantity::Acceleration,
            _ => Quantity::Displacement,
        }
    }

    fn suffix(&self) -> String {
        self.wheel_of()
            .map(|w| format!("_{}", w.label))
            .unwrap_or_default()
    }

    /// The CSV column name `<base>_<unit>[_<wheel>]`.
    pub fn name(&self) -> String {
        format!("{}_{}{}", self.base(), self.quantity().tag(), self.suffix())
    }

    /// The column name of its PSD, `<base>_psd_<unit²>_per_hz[_<wheel>]`.
    pub fn psd_name(&self) -> String {
        format!(
            "{}_psd_{}{}",
            self.base(),
            self.quantity().psd_tag(),
            self.suffix()
        )
    }

    /// SI unit of the values.
    pub fn unit(&self) -> &'static str {
        self.quantity().unit()
    }

    /// The channel whose column is `name`, among the standard ones of
    /// `system` with the track's channels at `sleeper`.
    pub fn parse(
        name: &str,
        system: &crate::model::system::System,
        sleeper: usize,
    ) -> Option<Channel> {
        Channel::standard(system, sleeper)
            .into_iter()
            .find(|c| c.name() == name)
    }

    /// The wheel this channel belongs to, if any (0-based).
    pub fn wheel(&self) -> Option<usize> {
        self.wheel_of().map(|w| w.index)
    }

    /// The wheel this channel belongs to, with its name.
    pub fn wheel_of(&self) -> Option<Wheel> {
        match self {
            Channel::WheelPosition { wheel }
            | Channel::ContactForce { wheel }
            | Channel::WheelDisplacement { wheel }
            | Channel::WheelAcceleration { wheel }
            | Channel::RailDisplacement { wheel }
            | Channel::RailAcceleration { wheel }
            | Channel::Irregularity { wheel } => Some(*wheel),
            _ => None,
        }
    }

    /// The sleeper this channel belongs to, if any (0-based on the line).
    pub fn sleeper(&self) -> Option<usize> {
        match self {
            Channel::RailAboveSleeperDisplacement { sleeper }
            | Channel::RailAboveSleeperAcceleration { sleeper }
            | Channel::BedDisplacement { sleeper, .. }
            | Channel::BedAcceleration { sleeper, .. }
            | Channel::PadForce { sleeper }
            | Channel::SleeperSupportForce { sleeper } => Some(*sleeper),
            _ => None,
        }
    }

    /// The value of this channel in `view`.
    pub fn value(&self, view: &StepView<'_>) -> f64 {
        self.value_in(view, &mut RowCache::default())
    }

    /// [`Channel::value`] with what the channels of one row share kept in
    /// `cache` (call [`RowCache::next_row`] between rows).
    pub fn value_in(&self, view: &StepView<'_>, cache: &mut RowCache) -> f64 {
        let sys = view.system();
        let (xv, vv, av) = view.vehicle_motion();
        match *self {
            Channel::Time => view.time(),
            Channel::WheelPosition { wheel } => view.wheel_positions()[wheel.index],
            Channel::ContactForce { wheel } => view.contact_forces()[wheel.index],
            Channel::WheelDisplacement { wheel } => xv[sys.vehicle.wheel_dofs[wheel.index]],
            Channel::WheelAcceleration { wheel } => av[sys.vehicle.wheel_dofs[wheel.index]],
            Channel::RailDisplacement { wheel } => view.rail_under_wheels()[wheel.index],
            Channel::RailAcceleration { wheel } => {
                view.rail_acceleration(view.wheel_positions()[wheel.index], &mut cache.moving)
            }
            Channel::Irregularity { wheel } => view.irregularities()[wheel.index],
            Channel::RailAboveSleeperDisplacement { sleeper } => cache.rail(view, sleeper)[0],
            Channel::RailAboveSleeperAcceleration { sleeper } => cache.rail(view, sleeper)[2],
            Channel::BedDisplacement { layer, sleeper } => {
                cache.bed(view, sleeper, layer.index())[0]
            }
            Channel::BedAcceleration { layer, sleeper } => {
                cache.bed(view, sleeper, layer.index())[2]
            }
            Channel::PadForce { sleeper } => {
                let r = cache.rail(view, sleeper);
                let s = cache.bed(view, sleeper, 0);
                // A non-uniform track's own pad (a window's track is uniform).
                let i = sys.local_sleeper(sleeper).unwrap_or(0);
                let (k, c) = (sys.track.pad_stiffness[i], sys.track.pad_damping[i]);
                k * (r[0] - s[0]) + c * (r[1] - s[1])
            }
            Channel::SleeperSupportForce { sleeper } => {
                let s = cache.bed(view, sleeper, 0);
                let b = if sys.track.bed.layers > 1 {
                    cache.bed(view, sleeper, 1)
                } else {
                    [0.0; 3]
                };
                let i = sys.local_sleeper(sleeper).unwrap_or(0);
                match sys.track.gaps.iter().position(|g| g.sleeper == i) {
                    Some(k) => view.gap_forces()[k],
                    None => {
                        let (k, c) = sys.track.bed.supports[i].sleeper_element();
                        k * (s[0] - b[0]) + c * (s[1] - b[1])
                    }
                }
            }
            Channel::SuspensionForce { name } => sys
                .vehicle
                .suspensions
                .iter()
                .find(|e| e.name == name)
                .map(|e| e.force(xv, vv))
                .unwrap_or(f64::NAN),
        }
    }

    /// The values of `channels` at `view` into `out` (cleared first), each
    /// rail section and bed layer evaluated once.
    pub fn row(
        channels: &[Channel],
        view: &StepView<'_>,
        cache: &mut RowCache,
        out: &mut Vec<f64>,
    ) {
        cache.next_row();
        out.clear();
        out.extend(channels.iter().map(|c| c.value_in(view, cache)));
    }

    /// The channels of one wheel, in history order.
    pub fn of_wheel(wheel: Wheel) -> [Channel; 7] {
        [
            Channel::WheelPosition { wheel },
            Channel::ContactForce { wheel },
            Channel::WheelDisplacement { wheel },
            Channel::WheelAcceleration { wheel },
            Channel::RailDisplacement { wheel },
            Channel::RailAcceleration { wheel },
            Channel::Irregularity { wheel },
        ]
    }

    /// The standard channels of a run of `system` monitoring `sleeper`
    /// (0-based on the line): per wheel position, contact force, wheel and
    /// rail displacement and acceleration, irregularity; the rail above the
    /// sleeper, its bed layers (displacement, acceleration), the rail-seat
    /// and sleeper-support forces; every suspension force.
    pub fn standard(system: &crate::model::system::System, sleeper: usize) -> Vec<Channel> {
        let mut c = vec![Channel::Time];
        for wheel in 0..system.n_wheels() {
            c.extend(Channel::of_wheel(Wheel::of(system, wheel)));
        }
        c.extend([
            Channel::RailAboveSleeperDisplacement { sleeper },
            Channel::RailAboveSleeperAcceleration { sleeper },
        ]);
        for &layer in BedLayer::ALL.iter().take(system.track.bed.layers) {
            c.push(Channel::BedDisplacement { layer, sleeper });
        }
        for &layer in BedLayer::ALL.iter().take(system.track.bed.layers) {
            c.push(Channel::BedAcceleration { layer, sleeper });
        }
        c.extend([
            Channel::PadForce { sleeper },
            Channel::SleeperSupportForce { sleeper },
        ]);
        for s in &system.vehicle.suspensions {
            c.push(Channel::SuspensionForce { name: s.name });
        }
        c
    }
}

/// What the channels of one row share: the rail above a sleeper and its
/// bed layers, evaluated once a row (for the last sleeper asked), and the
/// mode shapes of the rail there, kept between rows while the section
/// stays put on the modelled track.
#[derive(Debug, Clone, Default)]
pub struct RowCache {
    rail: Option<(usize, [f64; 3])>,
    bed: [Option<(usize, [f64; 3])>; 3],
    sleeper_shapes: RailShapes,
    moving: RailShapes,
}

impl RowCache {
    /// Forget the values of the previous row (the shapes stay).
    pub fn next_row(&mut self) {
        self.rail = None;
        self.bed = [None; 3];
    }

    /// The rail above sleeper `sleeper` (0-based on the line).
    fn rail(&mut self, view: &StepView<'_>, sleeper: usize) -> [f64; 3] {
        if let Some((k, r)) = self.rail {
            if k == sleeper {
                return r;
            }
        }
        let sys = view.system();
        let d = sys.track.rail.length / sys.track.n_sleepers() as f64;
        let x = (sleeper as f64 + 0.5) * d;
        let r = view.rail_motion_at(x, &mut self.sleeper_shapes);
        self.rail = Some((sleeper, r));
        r
    }

    /// Bed layer `layer` of sleeper `sleeper`.
    fn bed(&mut self, view: &StepView<'_>, sleeper: usize, layer: usize) -> [f64; 3] {
        match self.bed[layer] {
            Some((k, b)) if k == sleeper => b,
            _ => {
                let b = view.bed_motion(sleeper, layer);
                self.bed[layer] = Some((sleeper, b));
                b
            }
        }
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_the_unit_and_the_one_based_wheel() {
        assert_eq!(
            Channel::ContactForce { wheel: 0.into() }.name(),
            "contact_force_n_w1"
        );
        assert_eq!(
            Channel::RailDisplacement { wheel: 3.into() }.name(),
            "rail_displacement_m_w4"
        );
        assert_eq!(
            Channel::BedDisplacement {
                layer: BedLayer::Subballast,
                sleeper: 7
            }
            .name(),
            "subballast_displacement_m"
        );
        assert_eq!(
            Channel::SuspensionForce { name: "primary_2" }.name(),
            "primary_2_force_n"
        );
        assert_eq!(Channel::Time.unit(), "s");
        assert_eq!(
            Channel::RailAcceleration { wheel: 3.into() }.name(),
            "rail_acceleration_m_per_s2_w4"
        );
        assert_eq!(
            Channel::ContactForce { wheel: 3.into() }.psd_name(),
            "contact_force_psd_n2_per_hz_w4"
        );
        assert_eq!(Channel::PadForce { sleeper: 0 }.name(), "pad_force_n");
        assert_eq!(Channel::Irregularity { wheel: 1.into() }.wheel(), Some(1));
        let v2a4 = Wheel {
            index: 5,
            label: "v2a4",
        };
        assert_eq!(
            Channel::ContactForce { wheel: v2a4 }.name(),
            "contact_force_n_v2a4"
        );
        assert_eq!(
            Channel::ContactForce { wheel: v2a4 },
            Channel::ContactForce { wheel: 5.into() }
        );
    }
}
