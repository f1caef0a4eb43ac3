//! [`SimParams`]: every physical and numerical parameter of a run, as plain data, and
//! [`SPECS`], the table of them (name, label, unit, kind, valid range, slider, doc) that
//! every user reads: the command line, the URL, the JS hook, the app's panel, the A/B
//! setting, saved settings (`wire.rs`) and the blame of a refused change. Text becomes a
//! typed [`ParamValue`] only at those edges ([`ParamKey::parse`], [`Setting::parse`]).
//!
//! Here: the struct, its defaults, its derived quantities and its resolved JSON form;
//! `keys.rs`: the key table; `value.rs`: values, their parsing, and reading and writing
//! one key; `validate.rs`: whether a set is possible; `wire.rs`: the saved form;
//! `gravity.rs`: [`Gravity`].

mod gravity;
mod keys;
mod validate;
mod value;
mod wire;

use serde::{Deserialize, Serialize};

pub use gravity::Gravity;
pub use keys::{PARAM_KEYS, ParamKey, ParamKind, ParamSlider, ParamSpec, SPECS};
pub use validate::ALPHA_UNGUARDED;
pub use value::{ParamValue, Setting};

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
/// key by key through [`SPECS`]; older saves still load (see `wire.rs`).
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
    use super::ParamKind::{Count, Either, Number};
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
