//! The runs of `grainbox bench accuracy`: one simulation from its scene and seed, warmed up
//! until the gas has relaxed ([`Relaxation`]), then averaged with one or several field
//! samplers at once (the field knobs do not change a trajectory, so one run serves them
//! all), and timed by its thread's CPU time.

use std::time::Instant;

use super::super::CliError;
use crate::cli::progress::{Progress, run_sliced};
use grainbox_core::{NoSampler, Sampler, SimParams, Simulation};
use grainbox_measure::analysis::convection;
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};
use grainbox_measure::relaxation::Relaxation;

/// The calling thread's time on a CPU so far, s: from `/proc/thread-self/schedstat`
/// (Linux, nanoseconds), else `None`. On a machine shared with other work this is the
/// time the run would take on an idle core; the elapsed wall time would also count the
/// time the thread waited for one.
pub fn thread_cpu() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    (ns > 0.0).then_some(ns * 1e-9)
}

/// A clock for one thread's work: its CPU time where the system tells it, else the wall
/// time.
pub struct Clock {
    cpu: Option<f64>,
    wall: Instant,
}

impl Clock {
    /// Starts now.
    pub fn start() -> Self {
        Self {
            cpu: thread_cpu(),
            wall: Instant::now(),
        }
    }

    /// Seconds since the start: the CPU time, unless it is below [`CPU_RESOLUTION`]
    /// (the kernel accounts a running thread's time at its scheduler ticks, so a run of
    /// a few ms may read 0): then the wall time.
    pub fn seconds(&self) -> f64 {
        match (self.cpu, thread_cpu()) {
            (Some(a), Some(b)) if b - a >= CPU_RESOLUTION => b - a,
            _ => self.wall.elapsed().as_secs_f64(),
        }
    }
}

/// Shortest CPU time [`Clock`] trusts, s.
pub const CPU_RESOLUTION: f64 = 0.05;

/// Whether [`Clock`] measures CPU time here.
pub fn cpu_clock() -> bool {
    thread_cpu().is_some()
}

/// One run to do.
#[derive(Clone, Debug)]
pub struct Job {
    /// The physics.
    pub params: SimParams,
    /// Seed of the run.
    pub seed: u64,
    /// Averaging time after the warm-up, simulated s.
    pub time: f64,
    /// The field samplers, all fed by the same trajectory.
    pub fields: Vec<FieldConfig>,
    /// Averaging times (< `time`) at which every sampler's maps are also kept, s.
    pub snapshots: Vec<f64>,
    /// Time the run rather than measure with it: one sampler (or none), no maps kept.
    pub timing: bool,
}

/// One set of maps and what it cost.
#[derive(Clone, Debug)]
pub struct Maps {
    /// The averaged fields.
    pub fields: Fields,
    /// Convection intensity of the fields, mm/s.
    pub intensity: f64,
}

/// What a [`Job`] gave.
#[derive(Clone, Debug)]
pub struct Done {
    /// The job.
    pub job: Job,
    /// Global time at which the gas counted as relaxed, simulated s.
    pub settled: f64,
    /// Whether the relaxation criterion gave up instead.
    pub gave_up: bool,
    /// The maps of every sampler at the end of the run (empty for a timing run).
    pub maps: Vec<Maps>,
    /// Every sampler's maps at each snapshot time (empty for a timing run).
    pub snapshots: Vec<Vec<Maps>>,
    /// [`Clock`] seconds of the averaging (the warm-up and the maps' analysis not
    /// included).
    pub cost: f64,
    /// Clock seconds of the averaging at each snapshot.
    pub snapshot_costs: Vec<f64>,
}

/// Several samplers on one run: each is asked when its own time comes.
struct Fan(Vec<FieldSampler>);

impl Sampler for Fan {
    fn next_sample_time(&self) -> f64 {
        self.0
            .iter()
            .map(Sampler::next_sample_time)
            .fold(f64::INFINITY, f64::min)
    }

    fn sample(&mut self, sim: &Simulation) {
        let now = sim.time();
        for s in &mut self.0 {
            if s.next_sample_time() <= now {
                s.sample(sim);
            }
        }
    }
}

/// Runs `sim` until the relaxation criterion is met (or gives up): (time, gave up).
pub fn relax(sim: &mut Simulation) -> (f64, bool) {
    let mut r = Relaxation::new(sim);
    while !r.state().is_done() {
        let t = sim.time() + r.block();
        sim.run(t, u64::MAX, &mut r);
    }
    let at = r.state().since().unwrap_or(sim.time());
    (
        at,
        matches!(
            r.state(),
            grainbox_measure::relaxation::RelaxState::GaveUp { .. }
        ),
    )
}

/// Runs `job`, reporting its averaging time to `progress`.
pub fn run(job: &Job, progress: &Progress) -> Result<Done, CliError> {
    let mut sim =
        Simulation::new(job.params, job.seed).map_err(|e| CliError::BadInput(e.to_string()))?;
    let (settled, gave_up) = relax(&mut sim);
    let maps = |s: &FieldSampler, sim: &Simulation| {
        let fields = s.fields();
        let intensity = convection(&fields, sim.geometry()).intensity;
        Maps { fields, intensity }
    };
    let t0 = sim.time();
    let mut done = Done {
        job: job.clone(),
        settled,
        gave_up,
        maps: Vec::new(),
        snapshots: Vec::new(),
        cost: 0.0,
        snapshot_costs: Vec::new(),
    };
    if job.timing && job.fields.is_empty() {
        let clock = Clock::start();
        run_sliced(&mut sim, t0 + job.time, &mut NoSampler, progress);
        done.cost = clock.seconds();
        return Ok(done);
    }
    let mut fan = Fan(job
        .fields
        .iter()
        .map(|&c| FieldSampler::new(&sim, c))
        .collect());
    let mut cost = 0.0;
    let mut stops: Vec<f64> = job.snapshots.clone();
    stops.push(job.time);
    for (k, &t) in stops.iter().enumerate() {
        let clock = Clock::start();
        run_sliced(&mut sim, t0 + t, &mut fan, progress);
        cost += clock.seconds();
        if k < job.snapshots.len() {
            if !job.timing {
                done.snapshots
                    .push(fan.0.iter().map(|s| maps(s, &sim)).collect());
            }
            done.snapshot_costs.push(cost);
        }
    }
    done.cost = cost;
    if !job.timing {
        done.maps = fan.0.iter().map(|s| maps(s, &sim)).collect();
    }
    Ok(done)
}
