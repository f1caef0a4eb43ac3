//! [`SimParams`]: every physical and numerical parameter of a run, as plain data, and
//! [`SPECS`], the table of them (name, label, unit, kind, valid range, slider, doc) that
//! every user reads: the command line, the URL, the JS hook, the app's panel, the A/B
//! setting, saved settings ([`wire`]) and the blame of a refused change. Text becomes a
//! typed [`ParamValue`] only at those edges ([`ParamKey::parse`], [`Setting::parse`]).

mod gravity;
mod wire;

use serde::{Deserialize, Serialize};

pub use gravity::Gravity;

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
/// value set is physically possible, [`SimParams::set_value`] changes one key. Saved (serde)
/// key by key through [`SPECS`]; older saves still load (see [`wire`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimParams {
    /// Number of disks (default: 1000).
    pub n: usize,
    /// Box width at the base, mm (default: 175, the experiment's cell).
    pub lx: f64,
    /// Box height, mm (default: 600).
    pub ly: f64,
    /// Where the effective gravity comes from: a plane tilted by θ rad (key `tilt`) or a
    /// number in mm/s² (key `g_eff`) (default: a tilt of 0.05 rad, g_eff ≈ 350 mm/s²).
    pub gravity: Gravity,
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
    /// Friction rate during flight, 1/s: dv/dt = −γ·v (default: 0, off).
    pub friction: f64,
    /// How friction runs, s: 0 for exact (the drag in closed form in every flight, the
    /// default); a positive step for the paper's time-stepped dynamics (every
    /// `friction_dt` all velocities × exp(−γ·dt)), kept for comparison.
    pub friction_dt: f64,
    /// Whether resting contacts are on: a slow disk that its supports really hold comes to
    /// rest and costs no events until something knocks it off (`resting.rs`); off, every
    /// disk flies and bounces as hard disks do (default: on).
    pub rest: bool,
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
            gravity: Gravity::Tilt(0.05),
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
            friction_dt: 0.0,
            rest: true,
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
    /// A new error for the key called `key` (which may be unknown: text from an edge).
    pub fn new(key: &str, message: impl Into<String>) -> Self {
        Self {
            key: key.to_owned(),
            message: message.into(),
        }
    }

    /// A new error for `key`.
    pub fn of(key: ParamKey, message: impl Into<String>) -> Self {
        Self::new(key.name(), message)
    }

    /// The key it names, if it is one of the table's.
    pub fn param(&self) -> Option<ParamKey> {
        ParamKey::from_name(&self.key)
    }
}

/// Below this disk-disk restitution the collapse guards may not both be off (tc = v_el = 0
/// is refused): the more inelastic the disks, the fewer in a row collapse (McNamara &
/// Young), and strongly inelastic disks do so in any dense spot within a few collision
/// times. Above it a collapse is possible too, in dense piles; the
/// stall detector then stops the run ([`crate::RunEnd::Stalled`]).
pub const ALPHA_UNGUARDED: f64 = 0.5;

/// Every parameter a user can set, in display order (the order of [`SPECS`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ParamKey {
    /// [`SimParams::n`].
    N,
    /// [`SimParams::lx`].
    Lx,
    /// [`SimParams::ly`].
    Ly,
    /// [`SimParams::gravity`] as [`Gravity::Tilt`].
    Tilt,
    /// [`SimParams::gravity`] as [`Gravity::Fixed`].
    GEff,
    /// [`SimParams::freq`].
    Freq,
    /// [`SimParams::amp`].
    Amp,
    /// [`SimParams::alpha`].
    Alpha,
    /// [`SimParams::alpha_w`].
    AlphaW,
    /// [`SimParams::alpha_b`].
    AlphaB,
    /// [`SimParams::wall_angle`].
    WallAngle,
    /// [`SimParams::base`].
    Base,
    /// [`SimParams::top`].
    Top,
    /// [`SimParams::tc`].
    Tc,
    /// [`SimParams::v_el`].
    VEl,
    /// [`SimParams::init_t`].
    InitT,
    /// [`SimParams::friction`].
    Friction,
    /// [`SimParams::friction_dt`].
    FrictionDt,
    /// [`SimParams::rest`].
    Rest,
}

/// What values a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    /// A whole number.
    Count,
    /// A finite number.
    Number,
    /// A finite number, or `auto` (unset: derived, see the parameter's doc).
    Auto,
    /// One of two keys that decide one quantity (gravity: `tilt` or `g_eff`), the other
    /// being the key named here. A finite number selects this key; while the other key
    /// decides, this one reads `auto`; setting it to `auto` hands the quantity, unchanged,
    /// to the other key.
    Either(ParamKey),
    /// One of these names.
    Choice(&'static [&'static str]),
}

/// A parameter's slider in the app.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSlider {
    /// Its ends, in the parameter's unit.
    pub range: (f64, f64),
    /// Logarithmic (else linear).
    pub log: bool,
}

impl ParamSlider {
    const fn linear(lo: f64, hi: f64) -> Option<Self> {
        Some(Self {
            range: (lo, hi),
            log: false,
        })
    }

    const fn log(lo: f64, hi: f64) -> Option<Self> {
        Some(Self {
            range: (lo, hi),
            log: true,
        })
    }
}

/// One parameter: its names, unit, the values it may take and its slider. Its default is
/// [`SimParams::default`]'s value (whose doc explains the numbers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// The key.
    pub key: ParamKey,
    /// Its name on the command line, in URLs, the JS hook and saved settings (e.g.
    /// `alpha_w`).
    pub name: &'static str,
    /// Its label in the app (e.g. `wall restitution α_w`).
    pub label: &'static str,
    /// Its unit (empty for none).
    pub unit: &'static str,
    /// What values it takes.
    pub kind: ParamKind,
    /// The range a number must lie in, inclusive (checked by [`SimParams::validate`]).
    pub valid: (f64, f64),
    /// The app's slider (None: no slider).
    pub slider: Option<ParamSlider>,
    /// Whether it changes the disks' room (the box, its walls, the base's band): when a
    /// change leaves too little room for the disks, the error names this key, not `n`.
    pub room: bool,
    /// What it is, in one line.
    pub doc: &'static str,
}

impl ParamSpec {
    /// Its default: [`SimParams::default`]'s value of it.
    pub fn default_value(&self) -> ParamValue {
        SimParams::default().value(self.key)
    }

    /// Its label with its unit, as the app shows it: `tilt θ (rad)`, `disks N`.
    pub fn caption(&self) -> String {
        if self.unit.is_empty() {
            self.label.to_owned()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }
}

use ParamKind::{Auto, Choice, Count, Either, Number};

/// What the rows of [`SPECS`] share unless they say otherwise.
const ROW: ParamSpec = ParamSpec {
    key: ParamKey::N,
    name: "",
    label: "",
    unit: "",
    kind: Number,
    valid: (0.0, f64::MAX),
    slider: None,
    room: false,
    doc: "",
};

/// The table of every parameter, in [`ParamKey`] order: the one place their names,
/// units, ranges and sliders are written down.
pub const SPECS: [ParamSpec; 19] = [
    ParamSpec {
        key: ParamKey::N,
        name: "n",
        label: "disks N",
        kind: Count,
        valid: (1.0, 1e6),
        slider: ParamSlider::log(1.0, 10_000.0),
        doc: "number of disks",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Lx,
        name: "lx",
        label: "box width lx",
        unit: "mm",
        valid: (2.0, 1e6),
        slider: ParamSlider::log(10.0, 2000.0),
        room: true,
        doc: "box width at the base",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Ly,
        name: "ly",
        label: "box height ly",
        unit: "mm",
        valid: (2.0, 1e6),
        slider: ParamSlider::log(10.0, 2000.0),
        room: true,
        doc: "box height",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Tilt,
        name: "tilt",
        label: "tilt θ",
        unit: "rad",
        kind: Either(ParamKey::GEff),
        valid: (0.0, std::f64::consts::FRAC_PI_2),
        slider: ParamSlider::linear(0.0, 0.3),
        doc: "tilt of the plane, selects g_eff = (5/7)·9810·sin θ; auto while g_eff is set",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::GEff,
        name: "g_eff",
        label: "gravity g_eff",
        unit: "mm/s²",
        kind: Either(ParamKey::Tilt),
        valid: (0.0, 1e7),
        slider: ParamSlider::linear(0.0, 10_000.0),
        doc: "effective gravity, set directly (selects it over the tilt); auto: from the tilt",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Freq,
        name: "freq",
        label: "frequency f",
        unit: "Hz",
        valid: (0.0, 1e5),
        slider: ParamSlider::linear(1.0, 100.0),
        doc: "driving frequency",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Amp,
        name: "amp",
        label: "amplitude A",
        unit: "mm",
        valid: (0.0, 1e6),
        slider: ParamSlider::linear(0.0, 10.0),
        room: true,
        doc: "driving amplitude (at most ly/4)",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Alpha,
        name: "alpha",
        label: "grain restitution α",
        valid: (0.0, 1.0),
        slider: ParamSlider::linear(0.0, 1.0),
        doc: "disk-disk normal restitution",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::AlphaW,
        name: "alpha_w",
        label: "wall restitution α_w",
        valid: (0.0, 1.0),
        slider: ParamSlider::linear(0.0, 1.0),
        doc: "disk-side-wall normal restitution",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::AlphaB,
        name: "alpha_b",
        label: "piston restitution α_b",
        valid: (0.0, 1.0),
        slider: ParamSlider::linear(0.0, 1.0),
        doc: "disk-piston normal restitution (base = piston)",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::WallAngle,
        name: "wall_angle",
        label: "wall angle φ",
        unit: "°",
        valid: (-45.0, 45.0),
        slider: ParamSlider::linear(-20.0, 20.0),
        room: true,
        doc: "tilt of each side wall from the vertical, > 0 inward",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Base,
        name: "base",
        label: "base",
        kind: Choice(&["thermal", "piston", "elastic"]),
        room: true,
        doc: "how the base drives the gas",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Top,
        name: "top",
        label: "top",
        kind: Choice(&["wall", "open"]),
        room: true,
        doc: "what closes the box at ly",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Tc,
        name: "tc",
        label: "collapse guard tc",
        unit: "s",
        doc: "TC-model time of the collapse guard",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::VEl,
        name: "v_el",
        label: "elastic threshold v_el",
        unit: "mm/s",
        doc: "impact speed below which contacts are elastic",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::InitT,
        name: "init_t",
        label: "initial temperature",
        unit: "mm²/s²",
        kind: Auto,
        doc: "temperature of the initial Maxwellian; auto: v0²",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Friction,
        name: "friction",
        label: "friction γ",
        unit: "1/s",
        doc: "friction rate during flight",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::FrictionDt,
        name: "friction_dt",
        label: "friction step",
        unit: "s",
        doc: "0: exact friction; > 0: the time step of the paper's time-stepped friction",
        ..ROW
    },
    ParamSpec {
        key: ParamKey::Rest,
        name: "rest",
        label: "resting contacts",
        kind: Choice(&["on", "off"]),
        doc: "on: slow disks that their supports hold come to rest (cheap piles); off: every disk keeps bouncing",
        ..ROW
    },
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

const fn names() -> [&'static str; SPECS.len()] {
    let mut out = [""; SPECS.len()];
    let mut i = 0;
    while i < SPECS.len() {
        out[i] = SPECS[i].name;
        i += 1;
    }
    out
}

/// The keys [`SimParams::set`] understands, in display order (the names of [`SPECS`]).
pub const PARAM_KEYS: [&str; SPECS.len()] = names();

impl ParamKey {
    /// Every key, in display order.
    pub const ALL: [ParamKey; SPECS.len()] = {
        let mut out = [ParamKey::N; SPECS.len()];
        let mut i = 0;
        while i < SPECS.len() {
            out[i] = SPECS[i].key;
            i += 1;
        }
        out
    };

    /// Its row of [`SPECS`].
    pub fn spec(self) -> &'static ParamSpec {
        &SPECS[self as usize]
    }

    /// Its name (e.g. `alpha_w`).
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// The key called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        SPECS.iter().find(|s| s.name == name).map(|s| s.key)
    }

    /// The key called `name`, or an error that lists the known ones.
    pub fn named(name: &str) -> Result<Self, ParamError> {
        Self::from_name(name.trim()).ok_or_else(|| {
            ParamError::new(
                name,
                format!("unknown key; known keys: {}", PARAM_KEYS.join(", ")),
            )
        })
    }

    /// Parses `text` as a value of this key (the edge where text becomes a value).
    pub fn parse(self, text: &str) -> Result<ParamValue, ParamError> {
        let key = self.name();
        let text = text.trim();
        match self.spec().kind {
            Count => text
                .parse()
                .map(ParamValue::Count)
                .map_err(|_| ParamError::new(key, format!("'{text}' is not a whole number ≥ 0"))),
            Number => parse_f64(key, text).map(ParamValue::Number),
            Auto | Either(_) => match text {
                "" | "auto" | "none" => Ok(ParamValue::Auto),
                v => parse_f64(key, v).map(ParamValue::Number),
            },
            Choice(options) => match (self, text) {
                (ParamKey::Base, "thermal") => Ok(ParamValue::Base(BaseModel::Thermal)),
                (ParamKey::Base, "piston") => Ok(ParamValue::Base(BaseModel::Piston)),
                (ParamKey::Base, "elastic") => Ok(ParamValue::Base(BaseModel::Elastic)),
                (ParamKey::Top, "wall") => Ok(ParamValue::Top(TopModel::Wall)),
                (ParamKey::Top, "open") => Ok(ParamValue::Top(TopModel::Open)),
                (ParamKey::Rest, "on") => Ok(ParamValue::Switch(true)),
                (ParamKey::Rest, "off") => Ok(ParamValue::Switch(false)),
                _ => Err(ParamError::new(
                    key,
                    format!("'{text}' is not one of {}", options.join(", ")),
                )),
            },
        }
    }
}

/// A parameter's value, typed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// A whole number (`n`).
    Count(usize),
    /// A number in the key's unit.
    Number(f64),
    /// Unset: derived (`init_t` from v0²), or decided by the other key of an
    /// [`ParamKind::Either`] pair (`g_eff` while the tilt decides).
    Auto,
    /// A base model.
    Base(BaseModel),
    /// A top model.
    Top(TopModel),
    /// A switch: `on` or `off`.
    Switch(bool),
}

impl ParamValue {
    /// The value as a number, where it is one.
    pub fn number(self) -> Option<f64> {
        match self {
            Self::Count(n) => Some(n as f64),
            Self::Number(v) => Some(v),
            _ => None,
        }
    }
}

impl From<f64> for ParamValue {
    fn from(v: f64) -> Self {
        Self::Number(v)
    }
}

impl From<usize> for ParamValue {
    fn from(n: usize) -> Self {
        Self::Count(n)
    }
}

impl From<BaseModel> for ParamValue {
    fn from(b: BaseModel) -> Self {
        Self::Base(b)
    }
}

impl From<bool> for ParamValue {
    fn from(on: bool) -> Self {
        Self::Switch(on)
    }
}

impl From<TopModel> for ParamValue {
    fn from(t: TopModel) -> Self {
        Self::Top(t)
    }
}

impl std::fmt::Display for ParamValue {
    /// As [`ParamKey::parse`] reads it back.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Count(n) => write!(f, "{n}"),
            Self::Number(v) => write!(f, "{v}"),
            Self::Auto => write!(f, "auto"),
            Self::Base(BaseModel::Thermal) => write!(f, "thermal"),
            Self::Base(BaseModel::Piston) => write!(f, "piston"),
            Self::Base(BaseModel::Elastic) => write!(f, "elastic"),
            Self::Top(TopModel::Wall) => write!(f, "wall"),
            Self::Top(TopModel::Open) => write!(f, "open"),
            Self::Switch(true) => write!(f, "on"),
            Self::Switch(false) => write!(f, "off"),
        }
    }
}

/// One key set to one value, typed: what `--set KEY=VALUE`, a URL pair and the JS hook's
/// `set` become once their text is parsed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// The key.
    pub key: ParamKey,
    /// Its value (of the key's kind).
    pub value: ParamValue,
}

impl Setting {
    /// `key` set to `value`.
    pub fn new(key: ParamKey, value: impl Into<ParamValue>) -> Self {
        Self {
            key,
            value: value.into(),
        }
    }

    /// Parses a key and its value from text (the edge: unknown keys and values that
    /// are not of the key's kind are refused here, with the key named).
    pub fn parse(key: &str, value: &str) -> Result<Self, ParamError> {
        let key = ParamKey::named(key)?;
        Ok(Self {
            key,
            value: key.parse(value)?,
        })
    }
}

impl std::fmt::Display for Setting {
    /// `key=value`, as [`Setting::parse`] reads it back.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.key.name(), self.value)
    }
}

impl SimParams {
    /// Effective gravity, mm/s² (see [`Gravity::g_eff`]).
    pub fn g_eff(&self) -> f64 {
        self.gravity.g_eff()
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
        self.amp * w * w / self.g_eff()
    }

    /// Temperature of the initial Maxwellian, mm²/s²: `init_t`, or v0² when unset.
    pub fn initial_temperature(&self) -> f64 {
        self.init_t.unwrap_or_else(|| self.v0_sq())
    }

    /// Whether some contact dissipates energy: α < 1, α_w < 1, or a piston with α_b < 1.
    pub fn dissipative(&self) -> bool {
        self.alpha < 1.0
            || self.alpha_w < 1.0
            || (self.base == BaseModel::Piston && self.alpha_b < 1.0)
    }

    /// Layers at rest, N·σ/lx (the paper's width series keeps it at 2.78).
    pub fn layers(&self) -> f64 {
        self.n as f64 / self.lx
    }

    /// The value of `key`, as set (`auto` where it is derived or the other key of its
    /// pair decides).
    pub fn value(&self, key: ParamKey) -> ParamValue {
        let opt = |v: Option<f64>| v.map_or(ParamValue::Auto, ParamValue::Number);
        match key {
            ParamKey::N => ParamValue::Count(self.n),
            ParamKey::Lx => ParamValue::Number(self.lx),
            ParamKey::Ly => ParamValue::Number(self.ly),
            ParamKey::Tilt => match self.gravity {
                Gravity::Tilt(theta) => ParamValue::Number(theta),
                Gravity::Fixed(_) => ParamValue::Auto,
            },
            ParamKey::GEff => match self.gravity {
                Gravity::Fixed(g) => ParamValue::Number(g),
                Gravity::Tilt(_) => ParamValue::Auto,
            },
            ParamKey::Freq => ParamValue::Number(self.freq),
            ParamKey::Amp => ParamValue::Number(self.amp),
            ParamKey::Alpha => ParamValue::Number(self.alpha),
            ParamKey::AlphaW => ParamValue::Number(self.alpha_w),
            ParamKey::AlphaB => ParamValue::Number(self.alpha_b),
            ParamKey::WallAngle => ParamValue::Number(self.wall_angle),
            ParamKey::Base => ParamValue::Base(self.base),
            ParamKey::Top => ParamValue::Top(self.top),
            ParamKey::Tc => ParamValue::Number(self.tc),
            ParamKey::VEl => ParamValue::Number(self.v_el),
            ParamKey::InitT => opt(self.init_t),
            ParamKey::Friction => ParamValue::Number(self.friction),
            ParamKey::FrictionDt => ParamValue::Number(self.friction_dt),
            ParamKey::Rest => ParamValue::Switch(self.rest),
        }
    }

    /// The number `key` stands for now, derived ones included: g_eff from the tilt, the
    /// tilt that gives a fixed g_eff (`None` where no tilt does), init_t = v0². `None` for
    /// the choices.
    pub fn resolved(&self, key: ParamKey) -> Option<f64> {
        match (key, self.value(key)) {
            (ParamKey::Tilt, ParamValue::Auto) => Gravity::tilt_for(self.g_eff()),
            (ParamKey::GEff, _) => Some(self.g_eff()),
            (ParamKey::InitT, _) => Some(self.initial_temperature()),
            (_, v) => v.number(),
        }
    }

    /// Sets `key` to `value`; on error (a value of the wrong kind, or `g_eff = auto` for
    /// a g_eff no tilt gives) `self` is unchanged. Nothing else changes: `tilt` and `g_eff`
    /// select how gravity is given ([`Gravity`]). Does not check the whole set: call
    /// [`SimParams::validate`] afterwards.
    pub fn set_value(&mut self, key: ParamKey, value: ParamValue) -> Result<(), ParamError> {
        let wrong = || ParamError::of(key, format!("'{value}' is not a value of it"));
        let number = || match value {
            ParamValue::Number(v) if v.is_finite() => Ok(v),
            _ => Err(wrong()),
        };
        let auto = || match value {
            ParamValue::Auto => Ok(None),
            _ => number().map(Some),
        };
        match key {
            ParamKey::N => match value {
                ParamValue::Count(n) => self.n = n,
                _ => return Err(wrong()),
            },
            ParamKey::Lx => self.lx = number()?,
            ParamKey::Ly => self.ly = number()?,
            ParamKey::Tilt => {
                self.gravity = match auto()? {
                    Some(theta) => Gravity::Tilt(theta),
                    None => self.gravity.as_fixed(),
                }
            }
            ParamKey::GEff => {
                self.gravity = match auto()? {
                    Some(g) => Gravity::Fixed(g),
                    None => self.gravity.as_tilt().ok_or_else(|| {
                        ParamError::of(
                            key,
                            format!(
                                "auto: no tilt gives {} mm/s² (at most {:.0}); set tilt instead",
                                self.g_eff(),
                                Gravity::MOST_TILTED
                            ),
                        )
                    })?,
                }
            }
            ParamKey::Freq => self.freq = number()?,
            ParamKey::Amp => self.amp = number()?,
            ParamKey::Alpha => self.alpha = number()?,
            ParamKey::AlphaW => self.alpha_w = number()?,
            ParamKey::AlphaB => self.alpha_b = number()?,
            ParamKey::WallAngle => self.wall_angle = number()?,
            ParamKey::Base => match value {
                ParamValue::Base(b) => self.base = b,
                _ => return Err(wrong()),
            },
            ParamKey::Top => match value {
                ParamValue::Top(t) => self.top = t,
                _ => return Err(wrong()),
            },
            ParamKey::Tc => self.tc = number()?,
            ParamKey::VEl => self.v_el = number()?,
            ParamKey::InitT => self.init_t = auto()?,
            ParamKey::Friction => self.friction = number()?,
            ParamKey::FrictionDt => self.friction_dt = number()?,
            ParamKey::Rest => match value {
                ParamValue::Switch(on) => self.rest = on,
                _ => return Err(wrong()),
            },
        }
        Ok(())
    }

    /// Applies `s` (see [`SimParams::set_value`]).
    pub fn apply(&mut self, s: Setting) -> Result<(), ParamError> {
        self.set_value(s.key, s.value)
    }

    /// Sets one key from its text value (the text edge, e.g. for scripted tests); on
    /// error `self` is unchanged. Does not check the whole set: call
    /// [`SimParams::validate`] afterwards.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        self.apply(Setting::parse(key, value)?)
    }

    /// The value of `key` as text (the inverse of [`SimParams::set`]).
    pub fn get(&self, key: &str) -> Option<String> {
        ParamKey::from_name(key).map(|k| self.value(k).to_string())
    }

    /// Checks that every value is possible: each number in its [`ParamSpec::valid`]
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
        Ok(())
    }

    /// A JSON object of every key, resolved ([`SimParams::resolved`]: both `tilt` and
    /// `g_eff` are numbers, whichever decides; `tilt` is null for a fixed g_eff no tilt
    /// gives), plus the derived `v0` (mm/s) and `gamma`.
    pub fn resolved_json(&self) -> serde_json::Value {
        let mut map = serde_json::Map::new();
        for key in ParamKey::ALL {
            let value = match (self.resolved(key), self.value(key)) {
                (_, ParamValue::Count(n)) => serde_json::json!(n),
                (Some(v), _) => serde_json::json!(v),
                (None, ParamValue::Auto) => serde_json::Value::Null,
                (None, v) => serde_json::json!(v.to_string()),
            };
            map.insert(key.name().to_owned(), value);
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
        assert!((p.g_eff() - 350.2).abs() < 0.5, "g = {}", p.g_eff());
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
    fn the_table_is_in_key_order_and_its_values_are_typed() {
        for (i, spec) in SPECS.iter().enumerate() {
            assert_eq!(spec.key as usize, i, "{} out of order", spec.name);
            assert_eq!(ParamKey::from_name(spec.name), Some(spec.key));
            let d = SimParams::default();
            let v = d.value(spec.key);
            assert_eq!(spec.key.parse(&v.to_string()), Ok(v), "{}", spec.name);
            if let (Some(x), Count | Number) = (v.number(), spec.kind) {
                assert!(
                    (spec.valid.0..=spec.valid.1).contains(&x),
                    "{} default",
                    spec.name
                );
            }
            if let Either(other) = spec.kind {
                assert_eq!(other.spec().kind, Either(spec.key), "{} pairs", spec.name);
            }
        }
        let mut p = SimParams::default();
        assert!(p.set_value(ParamKey::AlphaW, ParamValue::Count(1)).is_err());
        p.set_value(ParamKey::AlphaW, ParamValue::Number(0.5))
            .expect("a number");
        assert_eq!(p.alpha_w, 0.5);
    }

    #[test]
    fn tilt_and_g_eff_each_select_their_way_and_change_nothing_else() {
        let mut p = SimParams::default();
        p.set("g_eff", "9810").expect("valid");
        assert_eq!(p.gravity, Gravity::Fixed(9810.0));
        assert_eq!(
            p.get("tilt").as_deref(),
            Some("auto"),
            "the other side reads auto"
        );
        assert_eq!(p.resolved(ParamKey::Tilt), None, "no tilt gives 9810 mm/s²");
        assert!(p.set("g_eff", "auto").is_err(), "no tilt to hand it to");
        let before = p;
        p.set("tilt", "0.1").expect("valid");
        assert_eq!(p.gravity, Gravity::Tilt(0.1));
        assert_eq!(p.get("g_eff").as_deref(), Some("auto"));
        assert_eq!(
            p,
            SimParams {
                gravity: Gravity::Tilt(0.1),
                ..before
            }
        );
        // `auto` hands gravity to the other key, unchanged.
        let g = p.g_eff();
        p.set("tilt", "auto").expect("valid");
        assert_eq!(p.gravity, Gravity::Fixed(g));
        p.set("g_eff", "auto").expect("a tilt gives it");
        assert!((p.g_eff() - g).abs() < 1e-9);
        assert!(matches!(p.gravity, Gravity::Tilt(_)));
        assert!((p.resolved(ParamKey::Tilt).expect("a tilt") - 0.1).abs() < 1e-12);
    }

    /// A value of every key that is not its default, as [`SimParams::get`] writes it.
    const OTHER_VALUES: [(&str, &str); 19] = [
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
        ("rest", "off"),
    ];

    /// Every field of [`SimParams`] is reached by a key of the table: all keys set away
    /// from the defaults move every field, and the save (through the table) keeps them
    /// all. A new field without its row fails here (and the destructuring below does not
    /// compile until the field is named in it).
    #[test]
    fn the_table_reaches_every_field_of_sim_params() {
        let d = SimParams::default();
        let mut q = d;
        for (key, value) in OTHER_VALUES {
            q.set(key, value).expect("valid text");
        }
        let SimParams {
            n,
            lx,
            ly,
            gravity,
            freq,
            amp,
            alpha,
            alpha_w,
            alpha_b,
            wall_angle,
            base,
            top,
            tc,
            v_el,
            init_t,
            friction,
            friction_dt,
            rest,
        } = q;
        assert_ne!(n, d.n, "n");
        assert_ne!(lx, d.lx, "lx");
        assert_ne!(ly, d.ly, "ly");
        assert_ne!(gravity, d.gravity, "gravity");
        assert_ne!(freq, d.freq, "freq");
        assert_ne!(amp, d.amp, "amp");
        assert_ne!(alpha, d.alpha, "alpha");
        assert_ne!(alpha_w, d.alpha_w, "alpha_w");
        assert_ne!(alpha_b, d.alpha_b, "alpha_b");
        assert_ne!(wall_angle, d.wall_angle, "wall_angle");
        assert_ne!(base, d.base, "base");
        assert_ne!(top, d.top, "top");
        assert_ne!(tc, d.tc, "tc");
        assert_ne!(v_el, d.v_el, "v_el");
        assert_ne!(init_t, d.init_t, "init_t");
        assert_ne!(friction, d.friction, "friction");
        assert_ne!(friction_dt, d.friction_dt, "friction_dt");
        assert_ne!(rest, d.rest, "rest");
        let text = serde_json::to_string(&q).expect("saves");
        let back: SimParams = serde_json::from_str(&text).expect("loads");
        assert_eq!(back, q, "{text}");
    }

    /// Gravity changes only through its own keys: a fixed g_eff stays fixed whatever
    /// else is set, and setting the tilt selects the tilt visibly (g_eff then reads
    /// `auto`), it does not quietly drop a hidden field.
    #[test]
    fn only_tilt_or_g_eff_change_a_fixed_g_eff() {
        let fixed = Gravity::Fixed(2500.0);
        let p = SimParams {
            gravity: fixed,
            ..SimParams::default()
        };
        for (key, value) in OTHER_VALUES {
            let k = ParamKey::from_name(key).expect("known");
            if matches!(k.spec().kind, Either(_)) {
                continue;
            }
            let mut q = p;
            q.set(key, value).expect("valid text");
            assert_eq!(q.gravity, fixed, "{key} = {value} changed gravity");
            assert_eq!(q.value(ParamKey::GEff), ParamValue::Number(2500.0), "{key}");
        }
        let mut q = p;
        q.set_value(ParamKey::Tilt, ParamValue::Number(0.1))
            .expect("a tilt");
        assert_eq!(q.gravity, Gravity::Tilt(0.1));
        assert_eq!(
            q.value(ParamKey::GEff),
            ParamValue::Auto,
            "g_eff reads auto"
        );
        assert_eq!(
            SimParams {
                gravity: fixed,
                ..q
            },
            p,
            "nothing else changed"
        );
    }

    /// [`SimParams::validate`] reads each number's range from the table: a value past the
    /// upper end of its row is refused, with its key named.
    #[test]
    fn validate_reads_the_ranges_of_the_table() {
        for spec in &SPECS {
            let hi = spec.valid.1;
            if hi == f64::MAX || !matches!(spec.kind, Count | Number | Either(_)) {
                continue;
            }
            let mut p = SimParams::default();
            let beyond = 1.5 * hi + 1.0;
            let value = match spec.kind {
                Count => ParamValue::Count(beyond as usize),
                _ => ParamValue::Number(beyond),
            };
            p.set_value(spec.key, value).expect("of its kind");
            let e = p.validate().expect_err(spec.name);
            assert_eq!(e.key, spec.name, "{e}");
            assert_eq!(e.param(), Some(spec.key));
        }
    }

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
            let s = Setting::parse(key, value).expect("valid text");
            assert_eq!(Setting::parse(key, &s.value.to_string()), Ok(s), "{s}");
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
