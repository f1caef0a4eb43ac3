//! The samplers `grainbox run` uses: the time series and the vertical density profile.

use grainbox_core::{Sampler, Simulation};

/// One row of `series.csv`.
#[derive(Clone, Copy, Debug)]
pub struct SeriesRow {
    /// Time since the end of warm-up, s.
    pub t: f64,
    /// Σ|v|²/(2N), mm²/s².
    pub temperature: f64,
    /// Σ|v|²/2, mm²/s².
    pub kinetic: f64,
    /// g_eff·Σy, mm²/s².
    pub potential: f64,
    /// Σy/N, mm.
    pub mean_height: f64,
    /// Disk-disk collisions since the previous row.
    pub collisions: u64,
}

/// Samples the series every `dt` and the density profile every `profile_dt`.
pub struct RunSampler {
    /// Global time of the end of warm-up, s.
    pub t0: f64,
    /// Series interval, s.
    pub dt: f64,
    next_series: f64,
    last_collisions: u64,
    /// The rows so far.
    pub rows: Vec<SeriesRow>,
    /// Profile interval, s.
    pub profile_dt: f64,
    next_profile: f64,
    /// Strip height, mm.
    pub bin: f64,
    /// Disk counts per strip, summed over samples.
    pub counts: Vec<f64>,
    /// Number of profile samples.
    pub samples: u64,
}

impl RunSampler {
    /// Sampling from global time `t0` on.
    pub fn new(sim: &Simulation, dt: f64, profile_dt: f64, bin: f64) -> Self {
        let t0 = sim.time();
        let strips = (sim.geometry().ly / bin).ceil() as usize;
        Self {
            t0,
            dt,
            next_series: t0,
            last_collisions: sim.counters().disk_disk,
            rows: Vec::new(),
            profile_dt,
            next_profile: t0 + 0.5 * profile_dt,
            bin,
            counts: vec![0.0; strips.max(1)],
            samples: 0,
        }
    }

    /// Time-averaged number density per strip, per mm².
    pub fn density(&self, sim: &Simulation) -> Vec<f64> {
        let geom = sim.geometry();
        self.counts
            .iter()
            .enumerate()
            .map(|(k, &c)| {
                let (y0, y1) = (
                    k as f64 * self.bin,
                    ((k + 1) as f64 * self.bin).min(geom.ly),
                );
                let area = 0.5 * (geom.width_at(y0) + geom.width_at(y1)) * (y1 - y0);
                if self.samples == 0 || area <= 0.0 {
                    0.0
                } else {
                    c / self.samples as f64 / area
                }
            })
            .collect()
    }
}

impl Sampler for RunSampler {
    fn next_sample_time(&self) -> f64 {
        self.next_series.min(self.next_profile)
    }

    fn sample(&mut self, sim: &Simulation) {
        let t = sim.time();
        if t >= self.next_series {
            let n = sim.len() as f64;
            let (kinetic, height) = match sim.observables() {
                Some(o) => (o.kinetic, o.height),
                None => {
                    let mut s = 0.0;
                    sim.for_each_disk(|_, y, _, _| s += y);
                    (sim.kinetic_energy(), s)
                }
            };
            let collisions = sim.counters().disk_disk;
            self.rows.push(SeriesRow {
                t: t - self.t0,
                temperature: kinetic / n,
                kinetic,
                potential: sim.effects().gravity * height,
                mean_height: height / n,
                collisions: collisions - self.last_collisions,
            });
            self.last_collisions = collisions;
            self.next_series += self.dt;
        }
        if t >= self.next_profile {
            let last = self.counts.len() - 1;
            let bin = self.bin;
            let counts = &mut self.counts;
            sim.for_each_disk(|_, y, _, _| {
                // Truncation is the floor here (a negative height saturates to 0): no
                // libm call per disk.
                let k = ((y / bin) as usize).min(last);
                counts[k] += 1.0;
            });
            self.samples += 1;
            self.next_profile += self.profile_dt;
        }
    }
}
