//! [`World`]: one running simulation with its field measurements (A, or B of an A/B
//! comparison).

use super::budget::Chunked;
use super::measure::{Measure, Phase};
use super::state::FieldSettings;
use grainbox_core::{ParamError, RunEnd, SimParams, Simulation};
use grainbox_measure::Pair;
use grainbox_measure::tracers::Tracers;

/// One simulation and what is measured on it.
pub struct World {
    /// The simulation.
    pub sim: Simulation,
    /// Its fields, convection analysis and intensity history.
    pub measure: Measure,
    /// The simulated time real-time stepping aims at (it may lag behind after a busy
    /// frame and catch up later), global s.
    pub target: Option<f64>,
    /// The wall clock of the way to a picture since the last start or change.
    pub clock: PictureClock,
    /// The disks followed with their trails (none until the session asks for some).
    pub tracers: Tracers,
}

/// Wall-clock bookkeeping of one simulation's way to a picture: when the current start
/// (or parameter change) happened and how long the picture took.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PictureClock {
    /// Wall time of the start or change, s on the session's clock (set at the first frame
    /// after it).
    pub since: Option<f64>,
    /// Wall seconds from `since` until the phase reached [`Phase::Converged`].
    pub time_to_picture: Option<f64>,
    /// The phase at the last frame.
    pub phase: Option<Phase>,
    /// Each phase the frames saw since `since`, with the wall time (s since `since`) of
    /// the first frame that saw it.
    pub history: Vec<(Phase, f64)>,
}

impl PictureClock {
    /// Follows `phase` at wall time `now` (s): starts the clock at the first frame,
    /// stops it when the picture is ready.
    pub fn follow(&mut self, phase: Phase, now: f64) {
        let since = *self.since.get_or_insert(now);
        if phase == Phase::Converged && self.time_to_picture.is_none() {
            self.time_to_picture = Some(now - since);
        }
        if self.phase != Some(phase) {
            self.history.push((phase, now - since));
        }
        self.phase = Some(phase);
    }
}

impl World {
    /// A fresh simulation of `params` from `seed`.
    pub fn new(params: SimParams, seed: u64, fields: &FieldSettings) -> Result<Self, ParamError> {
        let sim = Simulation::new(params, seed)?;
        let measure = Measure::new(&sim, fields);
        let tracers = Tracers::with_count(&sim, 0);
        Ok(Self {
            sim,
            measure,
            target: None,
            clock: PictureClock::default(),
            tracers,
        })
    }

    /// A copy of `other`'s simulation as it is now, switched to `params`.
    pub fn fork(
        other: &World,
        params: SimParams,
        fields: &FieldSettings,
    ) -> Result<Self, ParamError> {
        let mut sim = other.sim.clone();
        sim.set_params(params)?;
        let measure = Measure::new(&sim, fields);
        let tracers = Tracers::with_count(&sim, other.tracers.count());
        Ok(Self {
            sim,
            measure,
            target: None,
            clock: PictureClock::default(),
            tracers,
        })
    }

    /// The phase of the way to a picture (see [`Measure::phase`]); settling from the
    /// moment the parameters change, before the measurements have seen it.
    pub fn phase(&self) -> Phase {
        if self.sim.generation() != self.measure.generation() {
            Phase::Settling
        } else {
            self.measure.phase()
        }
    }

    /// Changes the parameters live (see [`Simulation::set_params`]); the picture clock
    /// starts again.
    pub fn set_params(&mut self, params: SimParams) -> Result<(), ParamError> {
        if params == *self.sim.params() {
            return Ok(());
        }
        self.sim.set_params(params)?;
        self.clock = PictureClock::default();
        Ok(())
    }

    /// Runs until the gas has relaxed (the averages start), in steps of half a simulated
    /// second, for at most `max` simulated seconds, or until the simulation stalls
    /// ([`World::stall`]); the global time averaging started, s.
    pub fn settle(&mut self, max: f64) -> Option<f64> {
        let end = self.sim.time() + max;
        while self.sim.time() < end {
            if let Some(since) = self.measure.relaxation().since() {
                return Some(since);
            }
            let t = (self.sim.time() + 0.5).min(end);
            if self.advance_to(t) == RunEnd::Stalled {
                break;
            }
        }
        self.measure.relaxation().since()
    }

    /// What stopped the simulation's clock, if it stalled (it then stays paused until a
    /// parameter change or a restart).
    pub fn stall(&self) -> Option<String> {
        self.sim.stall().map(ToString::to_string)
    }

    /// Runs until the flow picture is ready (settled, then averaged until
    /// [`Phase::Converged`]), taking the fields every `check` simulated seconds, but for
    /// at most `max` simulated seconds. Deterministic: nothing depends on the wall clock.
    /// Returns whether the picture is ready; not when the simulation stalls on the way
    /// ([`World::stall`] says why).
    pub fn run_until_picture(&mut self, settings: &FieldSettings, check: f64, max: f64) -> bool {
        let end = self.sim.time() + max;
        loop {
            self.measure.refresh_now(&self.sim, settings);
            if self.phase() == Phase::Converged {
                return true;
            }
            if self.sim.time() >= end {
                return false;
            }
            let t = (self.sim.time() + check).min(end);
            if self.advance_to(t) == RunEnd::Stalled {
                return false;
            }
        }
    }

    /// Runs to global time `t` (however many events that takes), unless the simulation
    /// stalls first ([`RunEnd::Stalled`]).
    pub fn advance_to(&mut self, t: f64) -> RunEnd {
        self.run(t, u64::MAX)
    }

    /// Runs to global time `t_end` or for `max_events` events, feeding the field sampler
    /// and, when there are any, the tracers (without tracers the fields' sampler alone:
    /// tracers that are off cost nothing).
    pub fn run(&mut self, t_end: f64, max_events: u64) -> RunEnd {
        if self.tracers.count() == 0 {
            return self.sim.run(t_end, max_events, self.measure.sampler_mut());
        }
        let mut both = Pair {
            a: self.measure.sampler_mut(),
            b: &mut self.tracers,
        };
        self.sim.run(t_end, max_events, &mut both)
    }

    /// Follows `count` disks from now on (0: none).
    pub fn set_tracers(&mut self, count: usize) {
        if count != self.tracers.count() {
            self.tracers.set_count(&self.sim, count);
        }
    }

    /// Mean packing fraction: N·π(σ/2)² over the box's area.
    pub fn mean_packing(&self) -> f64 {
        let area = self.sim.geometry().area();
        if area > 0.0 {
            self.sim.len() as f64 * std::f64::consts::FRAC_PI_4 / area
        } else {
            0.0
        }
    }
}

impl Chunked for World {
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// A simulation that will never have another event, or that stalled (the core then
    /// refuses to run it until a parameter change: it stays paused), is done too.
    fn run_chunk(&mut self, t_end: f64, max_events: u64) -> (u64, bool) {
        let before = self.sim.counters().total();
        let end = self.run(t_end, max_events);
        let events = self.sim.counters().total().saturating_sub(before);
        (events, end != RunEnd::Events)
    }
}
