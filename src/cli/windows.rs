//! `grainbox run --window S`: the convection of each successive window of `S` simulated
//! seconds of one trajectory, for long runs whose rolls may change (a single roll that
//! flips between clockwise and anticlockwise epochs). Written to `DIR/windows.csv`.

use std::io::Write as _;
use std::path::Path;

use grainbox_core::{Sampler, Simulation};
use grainbox_measure::analysis::{SideFlow, convection};
use grainbox_measure::fields::{FieldConfig, FieldSampler};

/// One window's convection.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowRow {
    /// Start and end of the window, simulated s from the start of the measurement.
    pub span: (f64, f64),
    /// Counted rolls ([`grainbox_measure::analysis::Convection::cells`]).
    pub cells: usize,
    /// Left/right symmetry of ψ (+1 two mirror rolls, −1 one roll filling the box).
    pub symmetry: f64,
    /// Direction of the flow along the left and right walls.
    pub sides: (SideFlow, SideFlow),
    /// Convection intensity and its error, mm/s.
    pub intensity: (f64, f64),
    /// Which way a single roll turns: Σψ / Σ|ψ| over the cells, in [−1, 1] (±1 for one
    /// sign everywhere, ≈ 0 for two opposite rolls). Positive: down the left wall, up the
    /// right one (anticlockwise seen with y up).
    pub turn: f64,
}

/// Samples the fields of one window at a time and analyses each as it closes.
pub struct WindowSampler {
    config: FieldConfig,
    length: f64,
    start: f64,
    t0: f64,
    inner: FieldSampler,
    /// The closed windows, in order.
    pub rows: Vec<WindowRow>,
}

impl WindowSampler {
    /// Windows of `length` simulated s from now, each sampled with `config`.
    pub fn new(sim: &Simulation, config: FieldConfig, length: f64) -> Self {
        Self {
            config,
            length,
            start: sim.time(),
            t0: sim.time(),
            inner: FieldSampler::new(sim, config),
            rows: Vec::new(),
        }
    }

    fn close(&mut self, sim: &Simulation) {
        let fields = self.inner.fields();
        let c = convection(&fields, sim.geometry());
        let (signed, total) = c
            .psi
            .iter()
            .filter(|p| p.is_finite())
            .fold((0.0, 0.0), |(s, t), &p| (s + p, t + p.abs()));
        let turn = if total > 0.0 {
            signed / total
        } else {
            f64::NAN
        };
        self.rows.push(WindowRow {
            span: (self.start - self.t0, sim.time() - self.t0),
            cells: c.cells,
            symmetry: c.symmetry,
            sides: (c.side_flow_left, c.side_flow_right),
            intensity: (c.intensity, c.intensity_err),
            turn,
        });
        self.start = sim.time();
        self.inner = FieldSampler::new(sim, self.config);
    }

    /// Closes the last window at the end of the run, if it is at least half a window
    /// long (a shorter one is left out).
    pub fn finish(&mut self, sim: &Simulation) {
        if sim.time() - self.start >= 0.5 * self.length {
            self.close(sim);
        }
    }

    /// Writes `windows.csv` into `dir`.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        let mut csv = std::io::BufWriter::new(std::fs::File::create(dir.join("windows.csv"))?);
        writeln!(
            csv,
            "t_start,t_end,cells,symmetry,side_flow_left,side_flow_right,intensity,intensity_err,turn"
        )?;
        for r in &self.rows {
            writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{}",
                r.span.0,
                r.span.1,
                r.cells,
                r.symmetry,
                r.sides.0.as_str(),
                r.sides.1.as_str(),
                r.intensity.0,
                r.intensity.1,
                r.turn
            )?;
        }
        csv.flush()
    }
}

impl Sampler for WindowSampler {
    fn next_sample_time(&self) -> f64 {
        self.inner.next_sample_time().min(self.start + self.length)
    }

    fn sample(&mut self, sim: &Simulation) {
        if sim.time() >= self.start + self.length {
            self.close(sim);
        }
        if self.inner.next_sample_time() <= sim.time() {
            self.inner.sample(sim);
        }
    }
}
