//! Validation: whether a set of parameters is physically possible.

use super::{ParamError, ParamKey, SPECS, SimParams, TopModel};

/// Below this disk-disk restitution the collapse guards may not both be off (tc = v_el = 0
/// is refused): the more inelastic the disks, the fewer in a row collapse (McNamara &
/// Young), and strongly inelastic disks do so in any dense spot within a few collision
/// times. Above it a collapse is possible too, in dense piles; the
/// stall detector then stops the run ([`crate::RunEnd::Stalled`]).
pub const ALPHA_UNGUARDED: f64 = 0.5;

impl SimParams {
    /// Checks that every value is possible: each number in its [`ParamSpec::valid`](super::ParamSpec::valid)
    /// range, then what depends on several (the amplitude and the box, walls that meet
    /// below the top). Whether `n` disks fit is checked when they are placed.
    pub fn validate(&self) -> Result<(), ParamError> {
        for spec in &SPECS {
            let Some(v) = self.value(spec.key).number() else {
                continue;
            };
            let (lo, hi) = spec.valid;
            if !v.is_finite() {
                return Err(ParamError::of(spec.key, "must be a finite number"));
            }
            if !(lo..=hi).contains(&v) {
                let unit = if spec.unit.is_empty() {
                    String::new()
                } else {
                    format!(" {}", spec.unit)
                };
                let range = match (lo, hi) {
                    (lo, f64::MAX) if lo == f64::MIN_POSITIVE => "must be > 0".to_owned(),
                    (lo, f64::MAX) => format!("must be at least {lo}{unit}"),
                    (lo, hi) => format!("must be in [{lo}, {hi}]{unit}"),
                };
                return Err(ParamError::of(spec.key, format!("{v} is outside: {range}")));
            }
        }
        if self.wall_angle.abs() >= 45.0 {
            return Err(ParamError::of(ParamKey::WallAngle, "must be within ±45°"));
        }
        if self.amp > self.ly / 4.0 {
            return Err(ParamError::of(
                ParamKey::Amp,
                "must be at most a quarter of ly",
            ));
        }
        let top_width = self.lx - 2.0 * self.ly * libm::tan(self.wall_angle.to_radians());
        if self.top == TopModel::Wall && top_width < 2.0 {
            return Err(ParamError::of(
                ParamKey::WallAngle,
                format!(
                    "walls leaning {}° inward meet below the top: the box is {top_width:.1} mm \
                     wide at y = ly (lower ly or the angle)",
                    self.wall_angle
                ),
            ));
        }
        if self.tc == 0.0 && self.v_el == 0.0 && self.alpha < ALPHA_UNGUARDED {
            return Err(ParamError::of(
                ParamKey::Tc,
                format!(
                    "tc = v_el = 0 switches the collapse guards off, and with α = {} below \
                     {ALPHA_UNGUARDED} nothing stops inelastic collapse: a few disks in a row \
                     collide infinitely often in a finite time and the clock stops; give tc \
                     (e.g. 1e-5 s) or v_el (e.g. 0.1 mm/s) a positive value",
                    self.alpha
                ),
            ));
        }
        Ok(())
    }
}
