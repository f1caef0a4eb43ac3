//! [`SimParams`]: every physical and numerical parameter of a run, as plain data.

use serde::{Deserialize, Serialize};

/// Earth's gravity, mm/s².
pub const G_EARTH: f64 = 9810.0;

/// How the base at y = 0 gives energy to the disks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BaseModel {
    /// Flux-weighted thermal wall at temperature v0² (the paper's simulations).
    Thermal,
    /// Sinusoidal piston y_p(t) = amp·sin(2π·freq·t) with restitution `alpha_b`.
    Piston,
    /// Static elastic floor: no driving (cooling tests).
    Elastic,
}

/// What closes the box at y = `ly`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TopModel {
    /// An elastic wall at y = `ly`.
    Wall,
    /// No top wall: disks may fly above `ly`.
    Open,
}

/// Every parameter of a simulation. Plain data; [`SimParams::validate`] says whether a
/// value set is physically possible, [`SimParams::set`] changes one key from text.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimParams {
    /// Number of disks (default: 1000).
    pub n: usize,
    /// Box width at the base, mm (default: 175, the experiment's cell).
    pub lx: f64,
    /// Box height, mm (default: 600).
    pub ly: f64,
    /// Tilt of the plane, rad; gives g_eff = (5/7)·9810·sin(tilt) (default: 0.05).
    pub tilt: f64,
    /// Effective gravity, mm/s²; when set it wins over `tilt` (default: unset).
    pub g_eff: Option<f64>,
    /// Driving frequency, Hz (default: 45).
    pub freq: f64,
    /// Driving amplitude, mm (default: 1.85).
    pub amp: f64,
    /// Disk-disk normal restitution, in [0, 1] (default: 0.9).
    pub alpha: f64,
    /// Disk-side-wall normal restitution, in [0, 1] (default: 0.7).
    pub alpha_w: f64,
    /// Disk-piston normal restitution, in [0, 1]; used by `base = piston` (default: 1).
    pub alpha_b: f64,
    /// Tilt of each side wall from the vertical, degrees; positive leans inward so the box
    /// narrows upwards (default: 0).
    pub wall_angle: f64,
    /// Base model (default: thermal).
    pub base: BaseModel,
    /// Top of the box (default: wall).
    pub top: TopModel,
    /// TC-model time of the collapse guard, s: a dissipative contact of a disk that
    /// collided less than `tc` ago is elastic (default: 1e-5, a steel bead's contact
    /// time).
    pub tc: f64,
    /// Elastic-velocity threshold of the collapse guard, mm/s: contacts with a normal
    /// impact speed below it are elastic (default: 0.1).
    pub v_el: f64,
    /// Temperature of the initial Maxwellian, mm²/s²; unset means v0² (default: unset).
    pub init_t: Option<f64>,
    /// Friction rate during flight, 1/s: dv/dt = −γ·v, time-stepped (default: 0, off).
    pub friction: f64,
    /// Time step of the friction ticker, s (default: 1e-3).
    pub friction_dt: f64,
}

impl Default for SimParams {
    /// The experiment of the paper's Fig. 2A: N = 1000 steel beads in a 175 × 600 mm cell
    /// tilted by 0.05 rad, driven at 45 Hz with 1.85 mm amplitude (v0 ≈ 370 mm/s), grains
    /// with α = 0.9 and polycarbonate walls with α_w = 0.7.
    fn default() -> Self {
        Self {
            n: 1000,
            lx: 175.0,
            ly: 600.0,
            tilt: 0.05,
            g_eff: None,
            freq: 45.0,
            amp: 1.85,
            alpha: 0.9,
            alpha_w: 0.7,
            alpha_b: 1.0,
            wall_angle: 0.0,
            base: BaseModel::Thermal,
            top: TopModel::Wall,
            tc: 1e-5,
            v_el: 0.1,
            init_t: None,
            friction: 0.0,
            friction_dt: 1e-3,
        }
    }
}

/// A parameter that could not be set, with a message that names the key.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The offending key (e.g. `alpha_w`).
    pub key: String,
    /// What is wrong, readable by a user.
    pub message: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

impl std::error::Error for ParamError {}

impl ParamError {
    /// A new error for `key`.
    pub fn new(key: &str, message: impl Into<String>) -> Self {
        Self {
            key: key.to_owned(),
            message: message.into(),
        }
    }
}

/// Below this disk-disk restitution the collapse guards may not both be off: the more
/// inelastic the disks, the fewer in a row collapse (McNamara & Young), and below 0.5 any
/// dense spot does so within a few collision times (measured: a driven dense gas stops the
/// clock within 10⁶ events for every α ≤ 0.5). Above it a collapse is possible too, in
/// dense piles; the stall detector then stops the run ([`crate::RunEnd::Stalled`]).
pub const ALPHA_UNGUARDED: f64 = 0.5;

/// The keys [`SimParams::set`] understands, in display order.
pub const PARAM_KEYS: &[&str] = &[
    "n",
    "lx",
    "ly",
    "tilt",
    "g_eff",
    "freq",
    "amp",
    "alpha",
    "alpha_w",
    "alpha_b",
    "wall_angle",
    "base",
    "top",
    "tc",
    "v_el",
    "init_t",
    "friction",
    "friction_dt",
];

fn parse_f64(key: &str, value: &str) -> Result<f64, ParamError> {
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| ParamError::new(key, format!("'{value}' is not a number")))?;
    if !v.is_finite() {
        return Err(ParamError::new(
            key,
            format!("'{value}' is not a finite number"),
        ));
    }
    Ok(v)
}

impl SimParams {
    /// Effective gravity, mm/s²: `g_eff` if set, else (5/7)·9810·sin(tilt).
    pub fn gravity(&self) -> f64 {
        self.g_eff
            .unwrap_or_else(|| 5.0 / 7.0 * G_EARTH * libm::sin(self.tilt))
    }

    /// Driving velocity scale squared, mm²/s²: v0² = (amp·2π·freq)²/2.
    pub fn v0_sq(&self) -> f64 {
        let w = self.amp * 2.0 * std::f64::consts::PI * self.freq;
        w * w / 2.0
    }

    /// Driving velocity scale v0, mm/s.
    pub fn v0(&self) -> f64 {
        self.v0_sq().sqrt()
    }

    /// Reduced peak acceleration of the driving, Γ = amp·(2π·freq)²/g_eff (∞ at g = 0).
    pub fn gamma(&self) -> f64 {
        let w = 2.0 * std::f64::consts::PI * self.freq;
        self.amp * w * w / self.gravity()
    }

    /// Temperature of the initial Maxwellian, mm²/s²: `init_t`, or v0² when unset.
    pub fn initial_temperature(&self) -> f64 {
        self.init_t.unwrap_or_else(|| self.v0_sq())
    }

    /// Whether some contact dissipates energy: α < 1, α_w < 1, or a piston with α_b < 1.
    pub fn dissipative(&self) -> bool {
        self.alpha < 1.0 || self.alpha_w < 1.0 || (self.base == BaseModel::Piston && self.alpha_b < 1.0)
    }

    /// Layers at rest, N·σ/lx (the paper's width series keeps it at 2.78).
    pub fn layers(&self) -> f64 {
        self.n as f64 / self.lx
    }

    /// Sets one key from its text value; on error `self` is unchanged. Does not check
    /// the whole set: call [`SimParams::validate`] afterwards.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        let mut next = *self;
        match key {
            "n" => {
                next.n = value.trim().parse().map_err(|_| {
                    ParamError::new(key, format!("'{value}' is not a whole number ≥ 0"))
                })?;
            }
            "lx" => next.lx = parse_f64(key, value)?,
            "ly" => next.ly = parse_f64(key, value)?,
            "tilt" => {
                next.tilt = parse_f64(key, value)?;
                next.g_eff = None;
            }
            "g_eff" => {
                next.g_eff = match value.trim() {
                    "" | "auto" | "none" => None,
                    v => Some(parse_f64(key, v)?),
                }
            }
            "freq" => next.freq = parse_f64(key, value)?,
            "amp" => next.amp = parse_f64(key, value)?,
            "alpha" => next.alpha = parse_f64(key, value)?,
            "alpha_w" => next.alpha_w = parse_f64(key, value)?,
            "alpha_b" => next.alpha_b = parse_f64(key, value)?,
            "wall_angle" => next.wall_angle = parse_f64(key, value)?,
            "base" => {
                next.base = match value.trim() {
                    "thermal" => BaseModel::Thermal,
                    "piston" => BaseModel::Piston,
                    "elastic" => BaseModel::Elastic,
                    _ => {
                        return Err(ParamError::new(
                            key,
                            format!("'{value}' is not one of thermal, piston, elastic"),
                        ));
                    }
                }
            }
            "top" => {
                next.top = match value.trim() {
                    "wall" => TopModel::Wall,
                    "open" => TopModel::Open,
                    _ => {
                        return Err(ParamError::new(
                            key,
                            format!("'{value}' is not one of wall, open"),
                        ));
                    }
                }
            }
            "tc" => next.tc = parse_f64(key, value)?,
            "v_el" => next.v_el = parse_f64(key, value)?,
            "init_t" => {
                next.init_t = match value.trim() {
                    "" | "auto" | "none" => None,
                    v => Some(parse_f64(key, v)?),
                }
            }
            "friction" => next.friction = parse_f64(key, value)?,
            "friction_dt" => next.friction_dt = parse_f64(key, value)?,
            _ => {
                return Err(ParamError::new(
                    key,
                    format!("unknown key; known keys: {}", PARAM_KEYS.join(", ")),
                ));
            }
        }
        *self = next;
        Ok(())
    }

    /// The value of `key` as text (the inverse of [`SimParams::set`]).
    pub fn get(&self, key: &str) -> Option<String> {
        let opt = |v: Option<f64>| v.map_or_else(|| "auto".to_owned(), |v| v.to_string());
        Some(match key {
            "n" => self.n.to_string(),
            "lx" => self.lx.to_string(),
            "ly" => self.ly.to_string(),
            "tilt" => self.tilt.to_string(),
            "g_eff" => opt(self.g_eff),
            "freq" => self.freq.to_string(),
            "amp" => self.amp.to_string(),
            "alpha" => self.alpha.to_string(),
            "alpha_w" => self.alpha_w.to_string(),
            "alpha_b" => self.alpha_b.to_string(),
            "wall_angle" => self.wall_angle.to_string(),
            "base" => match self.base {
                BaseModel::Thermal => "thermal",
                BaseModel::Piston => "piston",
                BaseModel::Elastic => "elastic",
            }
            .to_owned(),
            "top" => match self.top {
                TopModel::Wall => "wall",
                TopModel::Open => "open",
            }
            .to_owned(),
            "tc" => self.tc.to_string(),
            "v_el" => self.v_el.to_string(),
            "init_t" => opt(self.init_t),
            "friction" => self.friction.to_string(),
            "friction_dt" => self.friction_dt.to_string(),
            _ => return None,
        })
    }

    /// Checks that every value is possible (ranges, finiteness, a box a disk fits in).
    /// Whether `n` disks fit is checked when they are placed.
    pub fn validate(&self) -> Result<(), ParamError> {
        let finite = |key: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ParamError::new(key, "must be a finite number"))
            }
        };
        let at_least = |key: &str, v: f64, min: f64| {
            finite(key, v)?;
            if v >= min {
                Ok(())
            } else {
                Err(ParamError::new(
                    key,
                    format!("{v} is below the minimum {min}"),
                ))
            }
        };
        let unit = |key: &str, v: f64| {
            finite(key, v)?;
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(ParamError::new(key, format!("{v} is outside [0, 1]")))
            }
        };
        if self.n == 0 {
            return Err(ParamError::new("n", "needs at least one disk"));
        }
        if self.n > 1_000_000 {
            return Err(ParamError::new("n", "at most 1 000 000 disks"));
        }
        at_least("lx", self.lx, 2.0)?;
        at_least("ly", self.ly, 2.0)?;
        if self.lx > 1e6 || self.ly > 1e6 {
            return Err(ParamError::new(
                "lx",
                "the box may be at most 1e6 mm wide and high",
            ));
        }
        finite("tilt", self.tilt)?;
        if !(0.0..=std::f64::consts::FRAC_PI_2).contains(&self.tilt) {
            return Err(ParamError::new("tilt", "must be in [0, π/2] rad"));
        }
        if let Some(g) = self.g_eff {
            at_least("g_eff", g, 0.0)?;
            if g > 1e7 {
                return Err(ParamError::new("g_eff", "at most 1e7 mm/s²"));
            }
        }
        at_least("freq", self.freq, 0.0)?;
        at_least("amp", self.amp, 0.0)?;
        if self.freq > 1e5 {
            return Err(ParamError::new("freq", "at most 1e5 Hz"));
        }
        if self.amp > self.ly / 4.0 {
            return Err(ParamError::new("amp", "must be at most a quarter of ly"));
        }
        unit("alpha", self.alpha)?;
        unit("alpha_w", self.alpha_w)?;
        unit("alpha_b", self.alpha_b)?;
        finite("wall_angle", self.wall_angle)?;
        if self.wall_angle.abs() >= 45.0 {
            return Err(ParamError::new("wall_angle", "must be within ±45°"));
        }
        let top_width = self.lx - 2.0 * self.ly * libm::tan(self.wall_angle.to_radians());
        if self.top == TopModel::Wall && top_width < 2.0 {
            return Err(ParamError::new(
                "wall_angle",
                format!(
                    "walls leaning {}° inward meet below the top: the box is {top_width:.1} mm \
                     wide at y = ly (lower ly or the angle)",
                    self.wall_angle
                ),
            ));
        }
        at_least("tc", self.tc, 0.0)?;
        at_least("v_el", self.v_el, 0.0)?;
        if self.tc == 0.0 && self.v_el == 0.0 && self.alpha < ALPHA_UNGUARDED {
            return Err(ParamError::new(
                "tc",
                format!(
                    "tc = v_el = 0 switches the collapse guards off, and with α = {} below \
                     {ALPHA_UNGUARDED} nothing stops inelastic collapse: a few disks in a row \
                     collide infinitely often in a finite time and the clock stops; give tc \
                     (e.g. 1e-5 s) or v_el (e.g. 0.1 mm/s) a positive value",
                    self.alpha
                ),
            ));
        }
        if let Some(t) = self.init_t {
            at_least("init_t", t, 0.0)?;
        }
        at_least("friction", self.friction, 0.0)?;
        finite("friction_dt", self.friction_dt)?;
        if self.friction_dt <= 0.0 {
            return Err(ParamError::new("friction_dt", "must be > 0"));
        }
        Ok(())
    }

    /// A JSON object of every key, resolved, plus the derived `g_eff_resolved` (mm/s²) and
    /// `v0` (mm/s).
    pub fn resolved_json(&self) -> serde_json::Value {
        let mut map = serde_json::Map::new();
        for key in PARAM_KEYS {
            let value = match *key {
                "g_eff" => serde_json::json!(self.gravity()),
                "init_t" => serde_json::json!(self.initial_temperature()),
                "n" => serde_json::json!(self.n),
                "base" | "top" => serde_json::json!(self.get(key)),
                k => {
                    let text = self.get(k).unwrap_or_default();
                    serde_json::json!(text.parse::<f64>().unwrap_or(f64::NAN))
                }
            };
            map.insert((*key).to_owned(), value);
        }
        map.insert("v0".to_owned(), serde_json::json!(self.v0()));
        map.insert("gamma".to_owned(), serde_json::json!(self.gamma()));
        serde_json::Value::Object(map)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn experiment_defaults_match_the_paper() {
        let p = SimParams::default();
        assert!((p.v0() - 370.0).abs() < 1.0, "v0 = {}", p.v0());
        assert!(p.validate().is_ok());
        assert!((p.gravity() - 350.2).abs() < 0.5, "g = {}", p.gravity());
    }

    #[test]
    fn bad_values_are_rejected_and_leave_params_unchanged() {
        let mut p = SimParams::default();
        let before = p;
        assert!(p.set("n", "banana").is_err());
        assert!(p.set("alpha_w", "NaN").is_err());
        assert!(p.set("warp", "1").is_err());
        assert_eq!(p, before);
        p.set("alpha_w", "7").expect("parses");
        let err = p.validate().expect_err("alpha_w = 7 is invalid");
        assert_eq!(err.key, "alpha_w");
    }

    #[test]
    fn g_eff_wins_over_tilt_until_tilt_is_set_again() {
        let mut p = SimParams::default();
        p.set("g_eff", "9810").expect("valid");
        assert_eq!(p.gravity(), 9810.0);
        p.set("tilt", "0.1").expect("valid");
        assert!((p.gravity() - 5.0 / 7.0 * 9810.0 * 0.1f64.sin()).abs() < 1e-9);
    }

    /// A value of every key that is not its default, as [`SimParams::get`] writes it.
    const OTHER_VALUES: [(&str, &str); 18] = [
        ("n", "321"),
        ("lx", "77.5"),
        ("ly", "123.25"),
        ("tilt", "0.07"),
        ("g_eff", "1234.5"),
        ("freq", "33.3"),
        ("amp", "1.7"),
        ("alpha", "0.85"),
        ("alpha_w", "0.55"),
        ("alpha_b", "0.6"),
        ("wall_angle", "-4.5"),
        ("base", "piston"),
        ("top", "open"),
        ("tc", "0.00002"),
        ("v_el", "0.3"),
        ("init_t", "5000"),
        ("friction", "1.5"),
        ("friction_dt", "0.02"),
    ];

    #[test]
    fn every_key_round_trips_through_text() {
        let keys: Vec<&str> = OTHER_VALUES.iter().map(|(k, _)| *k).collect();
        assert_eq!(keys, PARAM_KEYS, "a value for every key, in order");
        let p = SimParams::default();
        for (key, value) in OTHER_VALUES {
            let mut q = p;
            q.set(key, value).expect("valid text");
            assert_ne!(q, p, "{key} = {value} changed nothing");
            assert_eq!(q.get(key).as_deref(), Some(value), "{key}");
            assert!(q.validate().is_ok(), "{key} = {value}: {:?}", q.validate());
        }
        // Back from all of them to the defaults, key by key ("auto" for g_eff and init_t).
        let mut q = p;
        for (key, value) in OTHER_VALUES {
            q.set(key, value).expect("valid text");
        }
        for key in PARAM_KEYS {
            q.set(key, &p.get(key).expect("known key")).expect("parses");
        }
        assert_eq!(q, p);
    }
}
