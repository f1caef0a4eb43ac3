//! [`Measure`]: the field sampler of one simulation, and the maps and convection analysis
//! taken from it every [`REFRESH_SECONDS`] of wall time (not every frame: the UI keeps
//! its 60 fps).
//!
//! The averages start only once the gas has relaxed ([`RelaxedFields`]: after the
//! start, a reset, a new seed or a parameter change the transient is discarded), and
//! every snapshot says how good a flow picture it is ([`PictureQuality`]). Together they
//! give the [`Phase`] the app shows and paces itself by.

use std::sync::atomic::{AtomicU64, Ordering};

use web_time::{Duration, Instant};

use super::state::FieldSettings;
use grainbox_core::Simulation;
use grainbox_measure::analysis::{Convection, convection};
use grainbox_measure::fields::{Averaging, DEFAULT_DT, FieldConfig, FieldSet, Fields};
use grainbox_measure::picture::PictureQuality;
use grainbox_measure::relaxation::{RelaxState, RelaxedFields};

/// Wall time between two recomputations of the maps and the analysis, s (at least; see
/// [`MAX_REFRESH_SHARE`]).
pub const REFRESH_SECONDS: f64 = 0.25;
/// Largest share of wall time the recomputations may take: when one takes longer than
/// this share of [`REFRESH_SECONDS`] (big grids, slow machines), they are spaced out.
pub const MAX_REFRESH_SHARE: f64 = 0.1;
/// Simulated time between two field samples by default, s ([`FieldSettings::dt`] sets
/// it).
pub const SAMPLE_DT: f64 = DEFAULT_DT;
/// Shortest and longest sampling interval the app accepts, s.
pub const DT_RANGE: (f64, f64) = (0.001, 1.0);
/// Most points kept in the intensity history (older ones are thinned out).
pub const HISTORY_POINTS: usize = 2000;

/// The next snapshot's version: unique across measures, so a texture never mistakes a
/// new simulation's first snapshot for one it has shown.
static NEXT_VERSION: AtomicU64 = AtomicU64::new(1);

/// Where a simulation's pictures are on their way to a converged state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The gas is still forgetting its start or the last change: nothing is averaged.
    Settling,
    /// The gas has relaxed; the maps average, but the flow picture is not ready yet.
    Averaging,
    /// The flow picture is ready (and goes on converging: see the maps' ±x %).
    Converged,
}

impl Phase {
    /// "settling", "averaging" or "converged".
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Settling => "settling",
            Self::Averaging => "averaging",
            Self::Converged => "converged",
        }
    }
}

/// Maps and analysis at one moment.
pub struct Snapshot {
    /// The coarse-grained fields.
    pub fields: Fields,
    /// The convection analysis of `fields`.
    pub convection: Convection,
    /// How good a flow picture `fields` is.
    pub picture: PictureQuality,
    /// Simulated time when taken, s.
    pub sim_time: f64,
    /// Unique to this snapshot among all simulations (textures update when it changes).
    pub version: u64,
}

impl Snapshot {
    /// The readouts as JSON (for `window.grainbox.status()`).
    pub fn summary_json(&self) -> serde_json::Value {
        let c = &self.convection;
        serde_json::json!({
            "sim_time": self.sim_time,
            "span": self.fields.span,
            "relative_error": self.fields.relative_error(),
            "nx": self.fields.nx,
            "ny": self.fields.ny,
            "cells": c.cells,
            "side_flow": c.side_flow.as_str(),
            "cell_width": finite(c.cell_width),
            "intensity": finite(c.intensity),
            "intensity_err": finite(c.intensity_err),
            "symmetry": finite(c.symmetry),
            "roll_centres": c.roll_centres,
            "side_flow_left": c.side_flow_left.as_str(),
            "side_flow_right": c.side_flow_right.as_str(),
            "picture_correlation": finite(self.picture.correlation),
            "picture_from_noise": finite(self.picture.from_noise),
            "picture_from_halves": finite(self.picture.from_halves),
            "picture_ready": self.picture.readiness.as_str(),
        })
    }
}

/// `v` as JSON, `null` when not finite (JSON has no NaN).
fn finite(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::Value::Null
    }
}

/// The field sampler of one simulation and what it has shown so far.
pub struct Measure {
    sampler: RelaxedFields,
    generation: u64,
    settings: FieldSettings,
    snapshot: Option<Snapshot>,
    last_refresh: Option<Instant>,
    /// Wall time the last recomputation took, s.
    cost: f64,
    /// Fields taken last call, waiting for their analysis (and what they cost, s).
    pending: Option<(Fields, f64)>,
    version: u64,
    /// Global simulated time the flow picture became ready, s (None: not yet, since the
    /// last restart of the averages).
    ready_at: Option<f64>,
    /// Convection intensity over simulated time: (t s, intensity).
    pub history: Vec<[f64; 2]>,
}

fn config(s: &FieldSettings) -> FieldConfig {
    FieldConfig {
        cell: s.cell.clamp(1.0, 200.0),
        dt: if s.dt.is_finite() {
            s.dt.clamp(DT_RANGE.0, DT_RANGE.1)
        } else {
            SAMPLE_DT
        },
        averaging: if s.window > 0.0 {
            Averaging::Window { seconds: s.window }
        } else {
            Averaging::Cumulative
        },
        want: FieldSet {
            density: true,
            velocity: true,
            temperature: true,
        },
    }
}

impl Measure {
    /// Starts measuring `sim` now: settling first, then averaging.
    pub fn new(sim: &Simulation, settings: &FieldSettings) -> Self {
        Self {
            sampler: RelaxedFields::new(sim, config(settings)),
            generation: sim.generation(),
            settings: *settings,
            snapshot: None,
            last_refresh: None,
            cost: 0.0,
            pending: None,
            version: 0,
            ready_at: None,
            history: Vec::new(),
        }
    }

    /// The phase: settling until the gas has relaxed, averaging until a snapshot says
    /// the flow picture is ready, converged from then on (until the next change).
    pub fn phase(&self) -> Phase {
        if !self.sampler.state().is_done() || self.sampler.generation() != self.generation {
            Phase::Settling
        } else if self.ready_at.is_none() {
            Phase::Averaging
        } else {
            Phase::Converged
        }
    }

    /// The simulation's generation (parameter set) the measurements are of.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Where the gas is on its way to a steady state.
    pub fn relaxation(&self) -> RelaxState {
        self.sampler.state()
    }

    /// Global simulated time the flow picture became ready, s.
    pub fn ready_at(&self) -> Option<f64> {
        self.ready_at
    }

    /// The sampler's configuration in force (what the simulation is sampled with).
    pub fn sampler_config(&self) -> &FieldConfig {
        self.sampler.sampler().config()
    }

    /// The sampler, for [`Simulation::run`].
    pub fn sampler_mut(&mut self) -> &mut RelaxedFields {
        &mut self.sampler
    }

    /// The latest maps and analysis, if any samples were taken.
    pub fn snapshot(&self) -> Option<&Snapshot> {
        self.snapshot.as_ref()
    }

    /// Starts the averages again (new grid if the box or the settings changed). After a
    /// parameter change of `sim` the gas settles first; otherwise (new field settings, or
    /// the user's "restart averages") it is still relaxed and averaging starts at once.
    pub fn reconfigure(&mut self, sim: &Simulation, settings: &FieldSettings) {
        let relaxed =
            sim.generation() == self.sampler.generation() && self.sampler.state().is_done();
        self.sampler = if relaxed {
            RelaxedFields::settled(sim, config(settings))
        } else {
            RelaxedFields::new(sim, config(settings))
        };
        self.generation = sim.generation();
        self.settings = *settings;
        self.snapshot = None;
        self.pending = None;
        self.last_refresh = None;
        self.ready_at = None;
    }

    /// Takes the fields and their analysis now, whatever the wall clock (deterministic:
    /// for headless renderings and tests).
    pub fn refresh_now(&mut self, sim: &Simulation, settings: &FieldSettings) {
        self.refresh(sim, settings, true);
    }

    /// Makes the next [`refresh`](Self::refresh) due, as if [`REFRESH_SECONDS`] of wall
    /// time had passed since the last one: tests run frames that refresh on their own,
    /// whatever the wall clock.
    #[cfg(test)]
    pub fn make_refresh_due(&mut self) {
        self.last_refresh = None;
    }

    /// Recomputes the maps and the analysis when [`REFRESH_SECONDS`] have passed (or
    /// `force`), spread over two calls (fields, then their analysis) so that no single
    /// frame pays for both. A parameter change of `sim` or new field settings restart the
    /// averages (the intensity history goes on, with a gap).
    pub fn refresh(&mut self, sim: &Simulation, settings: &FieldSettings, force: bool) {
        if sim.generation() != self.generation {
            // A parameter change: the sampler saw (or will see, at its next sample time) the
            // new generation and settles again by itself, at simulated times that do not
            // depend on when this frame came. Only what was shown is dropped here.
            self.generation = sim.generation();
            self.snapshot = None;
            self.pending = None;
            self.last_refresh = None;
            self.ready_at = None;
            self.history.push([sim.time(), f64::NAN]);
        }
        if *settings != self.settings {
            self.reconfigure(sim, settings);
            self.history.push([sim.time(), f64::NAN]);
        }
        if let Some((fields, fields_cost)) = self.pending.take() {
            let started = Instant::now();
            self.analyse(sim, fields);
            self.cost = fields_cost + started.elapsed().as_secs_f64();
            if !force {
                return;
            }
        }
        let interval = REFRESH_SECONDS.max(self.cost / MAX_REFRESH_SHARE);
        let due = self
            .last_refresh
            .is_none_or(|t| t.elapsed() >= Duration::from_secs_f64(interval));
        if !(due || force) {
            return;
        }
        if self.phase() == Phase::Settling {
            // Nothing is averaged yet (and old averages are not this system's).
            return;
        }
        if self
            .snapshot
            .as_ref()
            .is_some_and(|s| s.sim_time == sim.time())
        {
            // Nothing new since the last one (a paused simulation): the same maps again
            // would only add a duplicate point to the intensity history, and how many of
            // those a paused picture collects would depend on the frame rate.
            return;
        }
        let started = Instant::now();
        self.last_refresh = Some(started);
        let fields = self.sampler.fields();
        if fields.span <= 0.0 {
            return;
        }
        let cost = started.elapsed().as_secs_f64();
        if force {
            self.analyse(sim, fields);
            self.cost = started.elapsed().as_secs_f64();
        } else {
            self.pending = Some((fields, cost));
        }
    }

    /// Wall time the last recomputation took (fields and analysis), s.
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// Analyses `fields` and makes them the current snapshot.
    fn analyse(&mut self, sim: &Simulation, fields: Fields) {
        let convection = convection(&fields, sim.geometry());
        let picture = PictureQuality::of(&fields, &convection);
        if picture.ready() && self.ready_at.is_none() {
            self.ready_at = Some(sim.time());
        }
        self.version = NEXT_VERSION.fetch_add(1, Ordering::Relaxed);
        if convection.intensity.is_finite() {
            self.history.push([sim.time(), convection.intensity]);
            if self.history.len() > HISTORY_POINTS {
                // Keep every other point: the history stays bounded, its span whole.
                let mut k = 0;
                self.history.retain(|_| {
                    k += 1;
                    k % 2 == 0
                });
            }
        }
        self.snapshot = Some(Snapshot {
            fields,
            convection,
            picture,
            sim_time: sim.time(),
            version: self.version,
        });
    }
}
