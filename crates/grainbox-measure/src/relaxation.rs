//! When a gas has forgotten how it started: the relaxation criterion that discards the
//! transient after an opening, a reset, a new seed or any parameter change, and
//! [`RelaxedFields`], the field averages that start at that moment.
//!
//! # The criterion
//! [`Relaxation`] samples two global quantities of the gas, the kinetic energy per disk
//! K (mm²/s²) and the mean height H (mm), [`SAMPLES_PER_BLOCK`] times per block, and
//! averages them over consecutive blocks of `block` simulated seconds. The gas counts as
//! *settled* at the end of block m when the mean of blocks m−W+1..m and the mean of the
//! W blocks before it agree within [`Z`] standard errors, for K and for H, W =
//! [`WINDOW`]. The standard error of a difference of two W-block means is taken from
//! the scatter of the later window's blocks, s·√(2/W): the later window is the one that
//! is (nearly) stationary, so a trend in the earlier one cannot inflate the tolerance. A
//! quantity that does not fluctuate at all (a gas without gravity has a constant K when
//! elastic) is compared with a relative tolerance of [`FLAT`] instead.
//!
//! The block is the time the gas needs to redistribute itself vertically, the ballistic
//! time v/g with v the driving velocity v0 (or √T of the initial Maxwellian when there is
//! no driving), half of it, clamped to [`BLOCK_RANGE`]; without gravity the time a disk
//! at speed v needs to cross the box. So the earliest a gas can count as settled is 2W
//! blocks = 4 v/g after the start (4.2 s for the `experiment` scene, whose K and H level
//! off about 3 s after the disks are dropped). A gas that has not settled after
//! [`MAX_BLOCKS`] blocks (a gas that cools forever on an elastic floor, say) *gives up*:
//! its averages start anyway, and the state says so.

use grainbox_core::{Sampler, Simulation};

use crate::fields::{FieldConfig, FieldSampler, Fields};

/// Samples of K and H per block.
pub const SAMPLES_PER_BLOCK: usize = 10;
/// Blocks per window: the last W blocks are compared with the W before them.
pub const WINDOW: usize = 4;
/// Agreement required between the two windows, in standard errors of their difference.
pub const Z: f64 = 2.0;
/// Relative tolerance for a quantity without measurable scatter.
pub const FLAT: f64 = 1e-6;
/// Shortest and longest block, simulated s.
pub const BLOCK_RANGE: (f64, f64) = (0.05, 2.0);
/// Blocks after which the criterion gives up (the gas is not stationary).
pub const MAX_BLOCKS: usize = 120;

/// Where a gas is on its way to a steady state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RelaxState {
    /// Still drifting (or not yet watched long enough to tell).
    Settling,
    /// Stationary within its noise since global time `at`, s.
    Settled {
        /// Global simulated time the criterion was met, s.
        at: f64,
    },
    /// Not stationary after [`MAX_BLOCKS`] blocks; given up at global time `at`, s.
    GaveUp {
        /// Global simulated time the criterion gave up, s.
        at: f64,
    },
}

impl RelaxState {
    /// Whether the transient is over (settled, or given up on).
    pub fn is_done(self) -> bool {
        !matches!(self, Self::Settling)
    }

    /// The global time the transient ended, s (None while settling).
    pub fn since(self) -> Option<f64> {
        match self {
            Self::Settling => None,
            Self::Settled { at } | Self::GaveUp { at } => Some(at),
        }
    }
}

/// The relaxation criterion of the module doc, as a [`Sampler`] of one simulation.
#[derive(Clone, Debug)]
pub struct Relaxation {
    block: f64,
    /// Global time of the first sample of the current block, s.
    block_start: f64,
    /// Samples taken in the current block.
    taken: usize,
    sum_k: f64,
    sum_h: f64,
    /// Block means of K and H.
    blocks: Vec<(f64, f64)>,
    state: RelaxState,
    generation: u64,
    /// Global time watching started, s.
    started: f64,
}

/// The block length for `sim`'s parameters, s (see the module doc).
pub fn block_length(sim: &Simulation) -> f64 {
    let p = sim.params();
    let v = p.v0_sq().max(p.initial_temperature()).max(1.0).sqrt();
    let g = sim.effects().gravity;
    let time = if g > 0.0 {
        v / g
    } else {
        let geom = sim.geometry();
        geom.lx.min(geom.ly) / v
    };
    (0.5 * time).clamp(BLOCK_RANGE.0, BLOCK_RANGE.1)
}

/// Mean and standard deviation of `v`.
fn mean_sd(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = v.clone().count() as f64;
    let mean = v.clone().sum::<f64>() / n;
    let var = v.map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

impl Relaxation {
    /// Starts watching `sim` now.
    pub fn new(sim: &Simulation) -> Self {
        let block = block_length(sim);
        Self {
            block,
            block_start: sim.time(),
            taken: 0,
            sum_k: 0.0,
            sum_h: 0.0,
            blocks: Vec::new(),
            state: RelaxState::Settling,
            generation: sim.generation(),
            started: sim.time(),
        }
    }

    /// The state now.
    pub fn state(&self) -> RelaxState {
        self.state
    }

    /// Block length, simulated s.
    pub fn block(&self) -> f64 {
        self.block
    }

    /// Global time watching started (the start, or the last parameter change), s.
    pub fn started(&self) -> f64 {
        self.started
    }

    /// Block means so far: (K mm²/s², H mm).
    pub fn blocks(&self) -> &[(f64, f64)] {
        &self.blocks
    }

    /// Whether the two windows ending at the last block agree (the module doc).
    fn windows_agree(&self) -> bool {
        let m = self.blocks.len();
        if m < 2 * WINDOW {
            return false;
        }
        let early = &self.blocks[m - 2 * WINDOW..m - WINDOW];
        let late = &self.blocks[m - WINDOW..];
        let agree = |pick: fn(&(f64, f64)) -> f64| {
            let (a, _) = mean_sd(early.iter().map(pick));
            let (b, sd) = mean_sd(late.iter().map(pick));
            let tolerance = (Z * sd * (2.0 / WINDOW as f64).sqrt()).max(FLAT * b.abs());
            (a - b).abs() <= tolerance
        };
        agree(|b| b.0) && agree(|b| b.1)
    }

    fn close_block(&mut self, now: f64) {
        let n = self.taken as f64;
        self.blocks.push((self.sum_k / n, self.sum_h / n));
        self.taken = 0;
        self.sum_k = 0.0;
        self.sum_h = 0.0;
        self.block_start += self.block;
        if self.state == RelaxState::Settling {
            if self.windows_agree() {
                self.state = RelaxState::Settled { at: now };
            } else if self.blocks.len() >= MAX_BLOCKS {
                self.state = RelaxState::GaveUp { at: now };
            }
        }
    }
}

impl Sampler for Relaxation {
    fn next_sample_time(&self) -> f64 {
        if self.state.is_done() {
            return f64::INFINITY;
        }
        let step = self.block / SAMPLES_PER_BLOCK as f64;
        self.block_start + (self.taken as f64 + 0.5) * step
    }

    fn sample(&mut self, sim: &Simulation) {
        if sim.generation() != self.generation {
            *self = Self::new(sim);
            return;
        }
        if self.state.is_done() {
            return;
        }
        let n = sim.len().max(1) as f64;
        let (mut k, mut h) = (0.0, 0.0);
        sim.for_each_disk(|_, y, vx, vy| {
            k += 0.5 * (vx * vx + vy * vy);
            h += y;
        });
        self.sum_k += k / n;
        self.sum_h += h / n;
        self.taken += 1;
        if self.taken == SAMPLES_PER_BLOCK {
            self.close_block(sim.time());
        }
    }
}

/// Field averages of one simulation that start when the gas has relaxed
/// ([`Relaxation`]): nothing is averaged while it settles, and a parameter change (a new
/// generation of the simulation) starts the settling again. Deterministic: the averages
/// start at the simulated time the criterion is met, whatever the chunks the simulation
/// is run in.
#[derive(Clone, Debug)]
pub struct RelaxedFields {
    relaxation: Relaxation,
    fields: FieldSampler,
}

impl RelaxedFields {
    /// Starts watching `sim` now; its fields will be averaged with `config`.
    pub fn new(sim: &Simulation, config: FieldConfig) -> Self {
        Self {
            relaxation: Relaxation::new(sim),
            fields: FieldSampler::new(sim, config),
        }
    }

    /// A sampler that averages from the moment the gas is already known to have relaxed
    /// (a fresh average with new settings, say): no settling phase.
    pub fn settled(sim: &Simulation, config: FieldConfig) -> Self {
        let mut relaxation = Relaxation::new(sim);
        relaxation.state = RelaxState::Settled { at: sim.time() };
        Self {
            relaxation,
            fields: FieldSampler::new(sim, config),
        }
    }

    /// Where the gas is on its way to a steady state.
    pub fn state(&self) -> RelaxState {
        self.relaxation.state()
    }

    /// The simulation's generation (parameter set) the state is about.
    pub fn generation(&self) -> u64 {
        self.relaxation.generation
    }

    /// The relaxation criterion and its blocks.
    pub fn relaxation(&self) -> &Relaxation {
        &self.relaxation
    }

    /// The field sampler (empty while settling).
    pub fn sampler(&self) -> &FieldSampler {
        &self.fields
    }

    /// The fields averaged since the gas relaxed (none while settling: span 0; after a
    /// parameter change the old averages are dropped at the sampler's next sample time).
    pub fn fields(&self) -> Fields {
        self.fields.fields()
    }

    /// Simulated time averaged so far, s.
    pub fn span(&self) -> f64 {
        self.fields.span()
    }
}

impl Sampler for RelaxedFields {
    fn next_sample_time(&self) -> f64 {
        if self.relaxation.state().is_done() {
            self.fields.next_sample_time()
        } else {
            self.relaxation.next_sample_time()
        }
    }

    fn sample(&mut self, sim: &Simulation) {
        if sim.generation() != self.relaxation.generation {
            // Another system: settle again, and forget the averages of the old one.
            self.relaxation = Relaxation::new(sim);
            self.fields.restart_at(sim, sim.time());
            return;
        }
        if !self.relaxation.state().is_done() {
            self.relaxation.sample(sim);
            if let Some(at) = self.relaxation.state().since() {
                // Averaging starts exactly now: the first snapshot half a dt later.
                self.fields.restart_at(sim, at);
            }
            return;
        }
        self.fields.sample(sim);
    }
}
