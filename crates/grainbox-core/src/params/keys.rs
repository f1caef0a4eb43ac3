//! The key table: [`ParamKey`], one per parameter a user can set, and [`SPECS`], its row
//! of each (name, label, unit, kind, valid range, slider, doc): the one place they are
//! written down.

use super::value::parse_f64;
use super::{BaseModel, ParamError, ParamValue, SimParams, TopModel};

/// Every parameter a user can set, in display order (the order of [`SPECS`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ParamKey {
    /// [`SimParams::n`].
    N,
    /// [`SimParams::lx`].
    Lx,
    /// [`SimParams::ly`].
    Ly,
    /// [`SimParams::gravity`] as [`Gravity::Tilt`](super::Gravity::Tilt).
    Tilt,
    /// [`SimParams::gravity`] as [`Gravity::Fixed`](super::Gravity::Fixed).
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
