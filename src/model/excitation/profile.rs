//! A rail profile sampled at uniform spacing: the excitation of measured and
//! generated (random) profiles, the same rail under every wheel.

use super::Excitation;

/// Irregularity samples `depth[k]` at `start + k·spacing` (m), linearly
/// interpolated, zero outside the sampled stretch.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledProfile {
    pub start: f64,
    pub spacing: f64,
    pub depth: Vec<f64>,
}

impl Excitation for SampledProfile {
    fn irregularity(&self, _wheel: usize, x: f64) -> f64 {
        let u = (x - self.start) / self.spacing;
        if u.is_nan() || u < 0.0 || self.depth.len() < 2 {
            return 0.0;
        }
        let i = u.floor() as usize;
        if i + 1 >= self.depth.len() {
            return 0.0;
        }
        let f = u - i as f64;
        self.depth[i] * (1.0 - f) + self.depth[i + 1] * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampled_profile_interpolates() {
        let p = SampledProfile {
            start: 1.0,
            spacing: 0.5,
            depth: vec![0.0, 1.0, 3.0],
        };
        assert_eq!(p.irregularity(0, 1.25), 0.5);
        assert_eq!(p.irregularity(0, 1.75), 2.0);
        assert_eq!(p.irregularity(0, 0.5), 0.0);
        assert_eq!(p.irregularity(0, 2.5), 0.0);
        assert_eq!(p.irregularity(0, f64::NAN), 0.0);
    }
}
