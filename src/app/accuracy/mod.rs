//! How accurate the maps are, and what accuracy costs: the convergence readout
//! ([`Convergence`]), the time to reach a target error ([`estimate`]), the colour scale of
//! the standard-error maps ([`error_colour`]) and the accuracy presets ([`Preset`]) with
//! their measured price.
//!
//! # "maps converged to ±x %"
//! See [`Convergence`] (in the core, so that `grainbox run` reports the same figure).
//!
//! # Time to a target error
//! In cumulative averaging the errors fall as 1/√(averaging time), so from x_now after
//! t_now seconds of averaging, x_target needs t = t_now·(x_now/x_target)² seconds in all.
//! In a sliding window the errors stop falling once the window is full: a target that
//! would need more than the window is out of reach there.

use egui::Color32;
use serde::{Deserialize, Serialize};

use super::state::FieldSettings;
pub use grainbox_measure::fields::Convergence;
use prices::PresetPrice;
use prices_table::{MEASURED, PRICES};

#[cfg(test)]
mod app_tests;
pub mod prices;
mod prices_table;
use grainbox_measure::fields::DEFAULT_DT;

/// Target error of a fresh app, as a fraction (2 %).
pub const DEFAULT_TARGET: f64 = 0.02;
/// Smallest and largest target error the controls and the URL accept, fractions.
pub const TARGET_RANGE: (f64, f64) = (0.001, 0.5);
/// Lower and upper end of the standard-error maps' colour scale, % (logarithmic).
pub const ERROR_SCALE: (f64, f64) = (0.5, 50.0);

/// The accuracy view: what the user asked to see, and the target error. Kept apart from
/// [`FieldSettings`], since changing it must not restart the averages.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AccuracySettings {
    /// Show each map's relative standard error per cell (SE/value, %) instead of the
    /// value.
    pub stderr: bool,
    /// Target relative error of the estimate, a fraction (default 0.02 = 2 %).
    pub target: f64,
}

impl Default for AccuracySettings {
    fn default() -> Self {
        Self {
            stderr: false,
            target: DEFAULT_TARGET,
        }
    }
}

/// "±1.3 %" for a fraction, "–" when not finite.
pub fn percent(x: f64) -> String {
    if !x.is_finite() {
        "–".to_owned()
    } else if x >= 0.1 {
        format!("±{:.0} %", 100.0 * x)
    } else {
        format!("±{:.1} %", 100.0 * x)
    }
}

/// Total averaging time that brings the error from `x_now` (after `span` s of
/// averaging) down to `target`: span·(x_now/target)², s (∞ when unknown).
pub fn time_to_target(span: f64, x_now: f64, target: f64) -> f64 {
    if span > 0.0 && x_now.is_finite() && x_now > 0.0 && target > 0.0 {
        span * (x_now / target).powi(2)
    } else {
        f64::INFINITY
    }
}

/// How long until the maps reach the target error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Estimate {
    /// No error measured yet.
    Unknown,
    /// The maps are at or below the target.
    Reached,
    /// More averaging is needed.
    Needs {
        /// Simulated time still to average, s.
        more: f64,
        /// Averaging time in all (what has been averaged plus `more`), simulated s.
        total: f64,
        /// Wall time `more` takes at the current speed, s (`None` when paused or no rate
        /// is known yet).
        wall: Option<f64>,
        /// Whether the simulation is paused.
        paused: bool,
    },
    /// A sliding window of `window` simulated s holds too little: the target needs
    /// `total` simulated s of averaging.
    OutOfWindow {
        /// Averaging time the target needs, simulated s.
        total: f64,
        /// The window, simulated s.
        window: f64,
    },
}

/// The estimate for maps at error `x` (fraction) after `span` s of averaging, towards
/// `target` (fraction). `window` is the averaging window in simulated s (0 =
/// cumulative), `sim_per_wall` the measured simulated seconds per wall second (the
/// session's rate, so that a paused or frozen clock shows no wall-clock noise).
pub fn estimate(
    span: f64,
    x: f64,
    target: f64,
    window: f64,
    sim_per_wall: f64,
    running: bool,
) -> Estimate {
    if !(x.is_finite() && span > 0.0) {
        return Estimate::Unknown;
    }
    if x <= target {
        return Estimate::Reached;
    }
    let total = time_to_target(span, x, target);
    if window > 0.0 && total > window {
        return Estimate::OutOfWindow { total, window };
    }
    let more = (total - span).max(0.0);
    let wall = (running && sim_per_wall > 0.0).then(|| more / sim_per_wall);
    Estimate::Needs {
        more,
        total,
        wall,
        paused: !running,
    }
}

/// A duration for people: "40 s", "12 min", "3.5 h".
pub fn duration(s: f64) -> String {
    if !s.is_finite() {
        "–".to_owned()
    } else if s < 1.0 {
        "< 1 s".to_owned()
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

impl Estimate {
    /// One line for the panel, e.g. "±2.0 % in ≈ 85 s simulated, ≈ 28 s wall at the
    /// current speed".
    pub fn text(&self, target: f64) -> String {
        let goal = percent(target);
        match *self {
            Estimate::Unknown => format!("{goal}: no error measured yet"),
            Estimate::Reached => format!("{goal}: reached"),
            Estimate::Needs {
                more, wall, paused, ..
            } => {
                let wall = match (wall, paused) {
                    (Some(w), _) => format!("≈ {} wall at the current speed", duration(w)),
                    (None, true) => "wall time unknown (paused)".to_owned(),
                    (None, false) => "wall time: measuring the speed…".to_owned(),
                };
                format!("{goal} in ≈ {} simulated, {wall}", duration(more))
            }
            Estimate::OutOfWindow { total, window } => format!(
                "{goal} needs ≈ {} of averaging, more than the {} window: use cumulative",
                duration(total),
                duration(window)
            ),
        }
    }
}

/// Colour of a relative standard error `pct` (%) on the error maps' logarithmic scale
/// [`ERROR_SCALE`]: dark blue (≤ 0.5 %) → teal → green (5 %) → yellow → red (≥ 50 %);
/// grey for NaN (no data).
pub fn error_colour(pct: f64) -> Color32 {
    if !pct.is_finite() {
        let [r, g, b] = crate::palette::NO_DATA;
        return Color32::from_rgb(r, g, b);
    }
    let u = error_unit(pct);
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [20.0, 30.0, 110.0]),
        (0.3, [30.0, 140.0, 150.0]),
        (0.5, [110.0, 200.0, 70.0]),
        (0.75, [240.0, 200.0, 40.0]),
        (1.0, [220.0, 40.0, 40.0]),
    ];
    let k = STOPS
        .windows(2)
        .position(|w| u <= w[1].0)
        .unwrap_or(STOPS.len() - 2);
    let ((u0, c0), (u1, c1)) = (STOPS[k], STOPS[k + 1]);
    let s = ((u - u0) / (u1 - u0)).clamp(0.0, 1.0);
    let mix = |i: usize| (c0[i] + s * (c1[i] - c0[i])).round().clamp(0.0, 255.0) as u8;
    Color32::from_rgb(mix(0), mix(1), mix(2))
}

/// Where `pct` (%) sits on the error scale, 0 (bottom) … 1 (top), logarithmically.
pub fn error_unit(pct: f64) -> f64 {
    let (lo, hi) = ERROR_SCALE;
    ((pct.max(1e-12).ln() - lo.ln()) / (hi.ln() - lo.ln())).clamp(0.0, 1.0)
}

/// The error (%) at `u` (0 … 1) up the error scale: the inverse of [`error_unit`].
pub fn error_at(u: f64) -> f64 {
    let (lo, hi) = ERROR_SCALE;
    (lo.ln() + u * (hi.ln() - lo.ln())).exp()
}

/// An accuracy preset: values for the field knobs and the target error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// Coarse maps from a short window: settled within seconds, cheap.
    QuickLook,
    /// Medium cells and a half-minute window: maps that settle while a class watches
    /// and follow slow drifts.
    Classroom,
    /// The command line's defaults: cumulative averages on the paper's 10 mm grid.
    Measurement,
}

/// The knobs a [`Preset`] sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knobs {
    /// Map cell side, mm.
    pub cell: f64,
    /// Averaging window, simulated s (0 = cumulative).
    pub window: f64,
    /// Sampling interval, simulated s.
    pub dt: f64,
    /// Target error, fraction.
    pub target: f64,
}

impl Preset {
    /// Every preset, cheapest first.
    pub const ALL: [Preset; 3] = [Preset::QuickLook, Preset::Classroom, Preset::Measurement];

    /// The name in URLs (`preset=quick`).
    pub fn name(self) -> &'static str {
        match self {
            Preset::QuickLook => "quick",
            Preset::Classroom => "classroom",
            Preset::Measurement => "measurement",
        }
    }

    /// The preset called `name` ([`Preset::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The label on its button.
    pub fn label(self) -> &'static str {
        match self {
            Preset::QuickLook => "quick look",
            Preset::Classroom => "classroom",
            Preset::Measurement => "measurement",
        }
    }

    /// The knobs it sets.
    pub fn knobs(self) -> Knobs {
        match self {
            Preset::QuickLook => Knobs {
                cell: 20.0,
                window: 5.0,
                dt: 0.05,
                target: 0.10,
            },
            Preset::Classroom => Knobs {
                cell: 15.0,
                window: 30.0,
                dt: 0.02,
                target: 0.05,
            },
            Preset::Measurement => Knobs {
                cell: 10.0,
                window: 0.0,
                dt: DEFAULT_DT,
                target: DEFAULT_TARGET,
            },
        }
    }

    /// Sets its knobs in `fields` and `accuracy` (the rest stays).
    pub fn apply(self, fields: &mut FieldSettings, accuracy: &mut AccuracySettings) {
        let k = self.knobs();
        fields.cell = k.cell;
        fields.window = k.window;
        fields.dt = k.dt;
        accuracy.target = k.target;
    }

    /// The preset whose knobs `fields` and `accuracy` have, if any.
    pub fn matching(fields: &FieldSettings, accuracy: &AccuracySettings) -> Option<Self> {
        Self::ALL.into_iter().find(|p| {
            let k = p.knobs();
            (k.cell, k.window, k.dt, k.target)
                == (fields.cell, fields.window, fields.dt, accuracy.target)
        })
    }

    /// Its knobs, in words (the buttons' hover text).
    pub fn describe(self) -> String {
        let k = self.knobs();
        let averaging = if k.window > 0.0 {
            format!("{} s window", k.window)
        } else {
            "cumulative".to_owned()
        };
        format!(
            "{} mm cells, a sample every {} ms, {averaging}, target {}",
            k.cell,
            1e3 * k.dt,
            percent(k.target)
        )
    }

    /// Its measured accuracy, by `grainbox bench accuracy` ([`prices::PRICES`]).
    pub fn price(self) -> PresetPrice {
        let k = Self::ALL.iter().position(|&p| p == self).unwrap_or(0);
        PRICES.presets[k]
    }

    /// The expected error of its maps after `t` simulated seconds of averaging, in the
    /// bench's measure (RMS of the ν, T and u maps' relative errors against the exact
    /// model, on its own cells): a window holds at most its own length.
    pub fn error_after(self, t: f64) -> f64 {
        self.price().error_after(t)
    }

    /// Its price in a few words: "±9 % after 10 s, ±4 % after 60 s".
    pub fn price_text(self) -> String {
        format!(
            "{} after 10 s, {} after 60 s",
            percent(self.error_after(10.0)),
            percent(self.error_after(60.0))
        )
    }

    /// What the price means and where it comes from (the price label's hover text).
    pub fn price_details(self) -> String {
        let p = self.price();
        let k = self.knobs();
        let reach = match (p.time_to(k.target), k.window) {
            (t, _) if !t.is_finite() => format!(
                "{} is out of reach: its bias floor is {}",
                percent(k.target),
                prices::pct(p.bias)
            ),
            (t, w) if w > 0.0 && t > w => format!(
                "{} needs ≈ {} of averaging, more than its {} window",
                percent(k.target),
                duration(t),
                duration(w)
            ),
            (t, _) => format!(
                "{} needs ≈ {} of averaging (≈ {} of CPU at full speed)",
                percent(k.target),
                duration(t),
                duration(t * p.cost)
            ),
        };
        let line = PRICES
            .targets
            .iter()
            .find(|t| (t.target - k.target).abs() < 1e-9)
            .map(|t| {
                format!(
                    " Cheapest for {}: {}.",
                    percent(t.target),
                    prices::choice_text(&t.cells)
                )
            })
            .unwrap_or_default();
        format!(
            "Error of the maps against the exact model on its own cells (RMS of the ν, T \
             and u maps' relative errors; the readout above shows ν and T only): bias {}, \
             {} after 10 s and {} after 60 s of averaging; {reach}. Against the exact fields \
             its {} mm cells are at best {} off (the detail they cannot show).{line} \
             Measured by {}.",
            prices::bias_text(p.bias, p.bias_err),
            percent(self.error_after(10.0)),
            percent(self.error_after(60.0)),
            k.cell,
            prices::pct(p.resolution),
            MEASURED
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_to_target_follows_one_over_root_time() {
        // 10 s at 4 %: 2 % needs 4× the time.
        assert!((time_to_target(10.0, 0.04, 0.02) - 40.0).abs() < 1e-9);
        assert!(time_to_target(0.0, 0.04, 0.02).is_infinite());
        assert!(time_to_target(10.0, f64::INFINITY, 0.02).is_infinite());
    }

    #[test]
    fn estimates() {
        assert_eq!(estimate(0.0, 0.1, 0.02, 0.0, 1.0, true), Estimate::Unknown);
        assert_eq!(
            estimate(10.0, 0.01, 0.02, 0.0, 1.0, true),
            Estimate::Reached
        );
        let e = estimate(10.0, 0.04, 0.02, 0.0, 3.0, true);
        assert_eq!(
            e,
            Estimate::Needs {
                more: 30.0,
                total: 40.0,
                wall: Some(10.0),
                paused: false,
            }
        );
        assert!(
            e.text(0.02).contains("≈ 30 s simulated, ≈ 10 s wall"),
            "{}",
            e.text(0.02)
        );
        let paused = estimate(10.0, 0.04, 0.02, 0.0, 3.0, false);
        assert!(paused.text(0.02).contains("paused"));
        let w = estimate(10.0, 0.04, 0.02, 20.0, 3.0, true);
        assert_eq!(
            w,
            Estimate::OutOfWindow {
                total: 40.0,
                window: 20.0
            }
        );
    }

    #[test]
    fn presets_are_found_from_their_knobs() {
        for p in Preset::ALL {
            let (mut f, mut a) = (FieldSettings::default(), AccuracySettings::default());
            p.apply(&mut f, &mut a);
            assert_eq!(Preset::matching(&f, &a), Some(p));
            assert_eq!(Preset::from_name(p.name()), Some(p));
            f.cell += 1.0;
            assert_eq!(Preset::matching(&f, &a), None);
        }
        assert_eq!(
            Preset::matching(&FieldSettings::default(), &AccuracySettings::default()),
            Some(Preset::Measurement),
            "the defaults are the measurement preset"
        );
    }

    #[test]
    fn the_error_scale_is_logarithmic_and_inverts() {
        assert_eq!(error_unit(0.1), 0.0);
        assert_eq!(error_unit(100.0), 1.0);
        assert!((error_unit(5.0) - 0.5).abs() < 1e-12);
        assert!((error_at(error_unit(2.0)) - 2.0).abs() < 1e-9);
        assert_ne!(error_colour(1.0), error_colour(20.0));
    }
}
