//! Rainflow cycle counting (ASTM E1049-85 (2017), §5.4.4, the three-point
//! method with the starting-point rule): a load history reduced to its
//! turning points, then to cycles of range `|ΔF|` and mean, each counted
//! as one or one half. Written here rather than taken from a crate: none
//! on crates.io is maintained, and the algorithm is twenty lines.
//!
//! The turning points are found while the signal streams ([`Reversals`]),
//! so a long passage keeps only its peaks and valleys; a `gate` (the same
//! unit as the signal) drops reversals smaller than it (hysteresis
//! filtering: a noise ripple on a slope is not a cycle).

use serde::Serialize;

/// One counted cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cycle {
    /// Peak to valley, `|F_a − F_b|` (signal unit).
    pub range: f64,
    /// `(F_a + F_b)/2`.
    pub mean: f64,
    /// 1.0 for a closed cycle, 0.5 for a half cycle.
    pub count: f64,
}

/// The turning points of a streamed signal, with reversals smaller than
/// `gate` filtered out.
#[derive(Debug, Clone)]
pub struct Reversals {
    gate: f64,
    points: Vec<f64>,
    /// The running extreme since the last turning point, and whether it is
    /// a maximum (`Some(true)`), a minimum, or not yet known.
    candidate: Option<f64>,
    rising: Option<bool>,
}

impl Reversals {
    /// An empty record that ignores reversals smaller than `gate` (≥ 0).
    pub fn new(gate: f64) -> Self {
        Reversals {
            gate: gate.max(0.0),
            points: Vec::new(),
            candidate: None,
            rising: None,
        }
    }

    /// Take the next sample.
    pub fn push(&mut self, x: f64) {
        let Some(c) = self.candidate else {
            self.points.push(x);
            self.candidate = Some(x);
            return;
        };
        match self.rising {
            None => {
                // Direction from the first point, once it moves by the gate.
                let first = self.points[0];
                if (x - first).abs() > self.gate {
                    self.rising = Some(x > first);
                    self.candidate = Some(x);
                } else if (x - first).abs() > (c - first).abs() {
                    self.candidate = Some(x);
                }
            }
            Some(true) => {
                if x >= c {
                    self.candidate = Some(x);
                } else if c - x > self.gate {
                    self.points.push(c);
                    self.rising = Some(false);
                    self.candidate = Some(x);
                }
            }
            Some(false) => {
                if x <= c {
                    self.candidate = Some(x);
                } else if x - c > self.gate {
                    self.points.push(c);
                    self.rising = Some(true);
                    self.candidate = Some(x);
                }
            }
        }
    }

    /// The turning points, the last running extreme included.
    pub fn points(&self) -> Vec<f64> {
        let mut p = self.points.clone();
        if let (Some(c), Some(_)) = (self.candidate, self.rising) {
            p.push(c);
        }
        p
    }

    /// The turning points of a whole signal.
    pub fn of(x: &[f64], gate: f64) -> Vec<f64> {
        let mut r = Reversals::new(gate);
        x.iter().for_each(|&v| r.push(v));
        r.points()
    }
}

/// The rainflow cycles of a sequence of turning points (ASTM E1049-85
/// §5.4.4): with X the latest range and Y the one before it, while X ≥ Y,
/// Y is a cycle (half a cycle if it holds the starting point, which is
/// then dropped); the ranges left at the end are half cycles.
pub fn rainflow(points: &[f64]) -> Vec<Cycle> {
    let mut out = Vec::new();
    let mut stack: Vec<f64> = Vec::with_capacity(points.len());
    let half = |a: f64, b: f64, count: f64| Cycle {
        range: (a - b).abs(),
        mean: 0.5 * (a + b),
        count,
    };
    for &p in points {
        stack.push(p);
        while stack.len() >= 3 {
            let n = stack.len();
            let x = (stack[n - 1] - stack[n - 2]).abs();
            let y = (stack[n - 2] - stack[n - 3]).abs();
            if x < y {
                break;
            }
            if n == 3 {
                out.push(half(stack[0], stack[1], 0.5));
                stack.remove(0);
            } else {
                out.push(half(stack[n - 3], stack[n - 2], 1.0));
                stack.drain(n - 3..n - 1);
            }
        }
    }
    for w in stack.windows(2) {
        out.push(half(w[0], w[1], 0.5));
    }
    out
}

/// The number of cycles (half cycles as ½) whose range exceeds `threshold`.
pub fn count_above(cycles: &[Cycle], threshold: f64) -> f64 {
    cycles
        .iter()
        .filter(|c| c.range > threshold)
        .fold(0.0, |n, c| n + c.count)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn by_range(c: &[Cycle]) -> Vec<(f64, f64)> {
        let mut m: Vec<(f64, f64)> = Vec::new();
        for c in c {
            match m.iter_mut().find(|(r, _)| *r == c.range) {
                Some(e) => e.1 += c.count,
                None => m.push((c.range, c.count)),
            }
        }
        m.sort_by(|a, b| a.0.total_cmp(&b.0));
        m
    }

    /// ASTM E1049-85 Fig. 6 (the standard's worked example, Table 4):
    /// -2, 1, -3, 5, -1, 3, -4, 4, -2 gives ranges 3 (½), 4 (1½), 6 (½),
    /// 8 (1) and 9 (½).
    #[test]
    fn astm_e1049_example() {
        let p = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        assert_eq!(Reversals::of(&p, 0.0), p.to_vec());
        assert_eq!(
            by_range(&rainflow(&p)),
            vec![(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]
        );
    }

    /// A rail seat under a two-axle bogie, counted by hand: unloaded (0),
    /// the first axle (10 kN), between the axles (2), the second (8),
    /// unloaded again — one cycle 0–10–0 and one 2–8 between the axles;
    /// samples on the slopes and a 0.3 kN ripple under the gate are no
    /// turning points.
    #[test]
    fn a_bogie_passage_counted_by_hand() {
        let x = [
            0.0, 3.0, 7.0, 10.0, 9.7, 10.0, 6.0, 2.0, 5.0, 8.0, 7.0, 4.0, 0.0, 0.2, 0.0,
        ];
        assert_eq!(Reversals::of(&x, 0.5), vec![0.0, 10.0, 2.0, 8.0, 0.0]);
        let c = rainflow(&Reversals::of(&x, 0.5));
        assert_eq!(by_range(&c), vec![(6.0, 1.0), (10.0, 1.0)]);
        let small = c.iter().find(|c| c.range == 6.0).unwrap();
        assert_eq!((small.mean, small.count), (5.0, 1.0));
        assert_eq!(count_above(&c, 5.0), 2.0);
        assert_eq!(count_above(&c, 7.0), 1.0);
        // Without the gate the ripple is a cycle of its own.
        assert_eq!(Reversals::of(&x, 0.0).len(), 9);
    }

    /// A sine of n periods: n cycles of range 2A, whatever the phase of
    /// its start (the half cycles at the ends make up the last one).
    #[test]
    fn a_sine_has_one_cycle_per_period() {
        for phase in [0.0, 0.7, 2.0] {
            let x: Vec<f64> = (0..=2000)
                .map(|k| 3.0 * (2.0 * std::f64::consts::PI * 5.0 * k as f64 / 2000.0 + phase).sin())
                .collect();
            let c = rainflow(&Reversals::of(&x, 0.01));
            let big: f64 = c.iter().filter(|c| c.range > 5.9).map(|c| c.count).sum();
            assert!((big - 5.0).abs() <= 0.5, "phase {phase}: {big}");
            assert!(c.iter().all(|c| c.range <= 6.0 + 1e-12));
        }
    }
}
