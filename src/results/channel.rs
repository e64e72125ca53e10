//! Channels: what a history column measures, where, in which unit. The
//! column name (`<quantity>_<unit>[_w<j>]`, SI) is made here and only here.

use std::fmt;

use crate::solver::observe::StepView;

/// A layer of the track bed at the monitored sleeper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BedLayer {
    Sleeper,
    Ballast,
    Subballast,
}

impl BedLayer {
    /// The layers in DOF order (a two-layer bed has only the sleeper).
    pub const ALL: [BedLayer; 3] = [BedLayer::Sleeper, BedLayer::Ballast, BedLayer::Subballast];

    /// Index of the layer within a sleeper's bed DOFs.
    pub fn index(self) -> usize {
        self as usize
    }
    pub fn name(self) -> &'static str {
        match self {
            BedLayer::Sleeper => "sleeper",
            BedLayer::Ballast => "ballast",
            BedLayer::Subballast => "subballast",
        }
    }
}

/// One recorded signal. Wheels are 0-based here and 1-based in names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Time (s).
    Time,
    /// Wheel–rail contact force (N), Eq. (5).
    ContactForce { wheel: usize },
    /// Wheel displacement, downward (m).
    WheelDisplacement { wheel: usize },
    /// Rail deflection under the wheel, downward (m).
    RailDisplacement { wheel: usize },
    /// Irregularity under the wheel (m, positive = surface lower).
    Irregularity { wheel: usize },
    /// Displacement of a bed layer at the monitored sleeper, downward (m).
    BedDisplacement { layer: BedLayer },
    /// Force in a suspension element (N, compression positive).
    SuspensionForce { name: &'static str },
}

impl Channel {
    /// The CSV column name.
    pub fn name(&self) -> String {
        match self {
            Channel::Time => "time_s".into(),
            Channel::ContactForce { wheel } => format!("contact_force_n_w{}", wheel + 1),
            Channel::WheelDisplacement { wheel } => format!("wheel_displacement_m_w{}", wheel + 1),
            Channel::RailDisplacement { wheel } => format!("rail_displacement_m_w{}", wheel + 1),
            Channel::Irregularity { wheel } => format!("irregularity_m_w{}", wheel + 1),
            Channel::BedDisplacement { layer } => format!("{}_displacement_m", layer.name()),
            Channel::SuspensionForce { name } => format!("{name}_force_n"),
        }
    }

    /// SI unit of the values.
    pub fn unit(&self) -> &'static str {
        match self {
            Channel::Time => "s",
            Channel::ContactForce { .. } | Channel::SuspensionForce { .. } => "N",
            _ => "m",
        }
    }

    /// The wheel this channel belongs to, if any (0-based).
    pub fn wheel(&self) -> Option<usize> {
        match self {
            Channel::ContactForce { wheel }
            | Channel::WheelDisplacement { wheel }
            | Channel::RailDisplacement { wheel }
            | Channel::Irregularity { wheel } => Some(*wheel),
            _ => None,
        }
    }

    /// The value of this channel in `view`; `monitor` is the monitored
    /// sleeper (0-based).
    pub fn value(&self, view: &StepView<'_>, monitor: usize) -> f64 {
        let sys = view.system();
        let (xv, vv, _) = view.vehicle_motion();
        match *self {
            Channel::Time => view.time(),
            Channel::ContactForce { wheel } => view.contact_forces()[wheel],
            Channel::WheelDisplacement { wheel } => xv[sys.vehicle.wheel_dofs[wheel]],
            Channel::RailDisplacement { wheel } => view.rail_under_wheels()[wheel],
            Channel::Irregularity { wheel } => view.irregularities()[wheel],
            Channel::BedDisplacement { layer } => view.bed_motion(monitor, layer.index())[0],
            Channel::SuspensionForce { name } => sys
                .vehicle
                .suspensions
                .iter()
                .find(|e| e.name == name)
                .map(|e| e.force(xv, vv))
                .unwrap_or(f64::NAN),
        }
    }

    /// The standard channels of a run of `system`: per wheel contact force,
    /// wheel and rail displacement, irregularity; the bed layers at the
    /// monitored sleeper; every suspension force.
    pub fn standard(system: &crate::model::system::System) -> Vec<Channel> {
        let mut c = vec![Channel::Time];
        for wheel in 0..system.n_wheels() {
            c.extend([
                Channel::ContactForce { wheel },
                Channel::WheelDisplacement { wheel },
                Channel::RailDisplacement { wheel },
                Channel::Irregularity { wheel },
            ]);
        }
        for layer in BedLayer::ALL.iter().take(system.track.bed.layers) {
            c.push(Channel::BedDisplacement { layer: *layer });
        }
        for s in &system.vehicle.suspensions {
            c.push(Channel::SuspensionForce { name: s.name });
        }
        c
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
            Channel::ContactForce { wheel: 0 }.name(),
            "contact_force_n_w1"
        );
        assert_eq!(
            Channel::RailDisplacement { wheel: 3 }.name(),
            "rail_displacement_m_w4"
        );
        assert_eq!(
            Channel::BedDisplacement {
                layer: BedLayer::Subballast
            }
            .name(),
            "subballast_displacement_m"
        );
        assert_eq!(
            Channel::SuspensionForce { name: "primary_2" }.name(),
            "primary_2_force_n"
        );
        assert_eq!(Channel::Time.unit(), "s");
        assert_eq!(Channel::Irregularity { wheel: 1 }.wheel(), Some(1));
    }
}
