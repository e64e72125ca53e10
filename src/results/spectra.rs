//! Power spectral densities recorded while a run goes: one streaming Welch
//! estimate ([`WelchAccumulator`]) per channel, fed at every time step after
//! a settling time, so that a run of any length costs one segment of memory
//! per channel and no decimated (aliased) history is involved.

use crate::error::Result;
use crate::results::channel::{Channel, RowCache};
use crate::signal::spectrum::{Psd, WelchAccumulator, WelchParams};
use crate::solver::observe::{Control, Observer, StepView};

/// Streaming PSDs of `channels`, sampled every `every`-th step from the
/// first step at or after `settle_s`.
#[derive(Debug)]
pub struct SpectrumRecorder {
    channels: Vec<Channel>,
    acc: Vec<WelchAccumulator>,
    settle_s: f64,
    every: usize,
    /// Samples taken.
    samples: usize,
    cache: RowCache,
}

impl SpectrumRecorder {
    /// `dt` the time step (s): the sampling rate is `1/(every dt)`.
    pub fn new(
        channels: Vec<Channel>,
        settle_s: f64,
        dt: f64,
        every: usize,
        params: WelchParams,
    ) -> Result<Self> {
        let every = every.max(1);
        let fs = 1.0 / (dt * every as f64);
        let acc = channels
            .iter()
            .map(|_| WelchAccumulator::new(fs, params))
            .collect::<Result<Vec<_>>>()?;
        Ok(SpectrumRecorder {
            channels,
            acc,
            settle_s,
            every,
            samples: 0,
            cache: RowCache::default(),
        })
    }

    /// Samples taken per channel.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The estimates, one per channel.
    pub fn finish(self) -> Vec<(Channel, Psd)> {
        self.channels
            .into_iter()
            .zip(self.acc.into_iter().map(|a| a.finish()))
            .collect()
    }
}

impl Observer for SpectrumRecorder {
    fn observe(&mut self, v: &StepView<'_>) -> Control {
        // Half a step of tolerance on the settling time.
        if v.time() + 0.5 * v.dt() < self.settle_s || !v.step().is_multiple_of(self.every) {
            return Control::Continue;
        }
        self.cache.next_row();
        for (c, a) in self.channels.iter().zip(self.acc.iter_mut()) {
            a.push(c.value_in(v, &mut self.cache));
        }
        self.samples += 1;
        Control::Continue
    }
}
