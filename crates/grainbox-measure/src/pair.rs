//! [`Pair`]: two samplers fed by one run.

use grainbox_core::{Sampler, Simulation};

/// Two samplers as one: each is called at its own times (both when they ask for the
/// same time).
pub struct Pair<'a> {
    /// First sampler.
    pub a: &'a mut dyn Sampler,
    /// Second sampler.
    pub b: &'a mut dyn Sampler,
}

impl Sampler for Pair<'_> {
    fn next_sample_time(&self) -> f64 {
        self.a.next_sample_time().min(self.b.next_sample_time())
    }

    /// Serves the sampler whose time the run stopped at: the earlier of the two, both on
    /// a tie. (Compared with each other, not with `sim.time()`, which the simulation's
    /// rebased clock may round to just below the time asked for.)
    fn sample(&mut self, sim: &Simulation) {
        let (ta, tb) = (self.a.next_sample_time(), self.b.next_sample_time());
        if ta <= tb {
            self.a.sample(sim);
        }
        if tb <= ta {
            self.b.sample(sim);
        }
    }
}
