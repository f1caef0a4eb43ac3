//! [`Settings`]: everything the user chose, saved across reloads (eframe persistence) and
//! written into the URL. Plain data; the running simulations live in
//! [`super::session::Session`].

use serde::{Deserialize, Serialize};

pub use super::accuracy::AccuracySettings;
pub use crate::map_scale::MapScale;
use grainbox_core::{ParamKey, ParamValue, Setting, SimParams, scenes};
pub use grainbox_measure::tracers::{DEFAULT_TRACERS, MAX_TRACERS};

/// The scene a fresh app starts with.
pub const DEFAULT_SCENE: &str = "experiment";
/// The seed a fresh app starts with.
pub const DEFAULT_SEED: u64 = 1;

/// How fast the simulation runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Speed {
    /// Run as fast as the frame budget allows (else `factor` × real time).
    pub max: bool,
    /// Simulated seconds per wall-clock second when not `max` (default: 1).
    pub factor: f64,
    /// Wall time per frame the simulation may use, ms (default: 8).
    pub budget_ms: f64,
}

impl Default for Speed {
    fn default() -> Self {
        Self {
            max: false,
            factor: 1.0,
            budget_ms: 8.0,
        }
    }
}

/// Which layers the central view draws (any combination).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Overlays {
    /// The disks.
    pub disks: bool,
    /// Convection: mean-velocity arrows, stream-function contours, roll centres.
    pub cells: bool,
    /// Packing fraction ν (black → yellow).
    pub density: bool,
    /// Temperature T/v0² (black → red).
    pub temperature: bool,
}

impl Default for Overlays {
    fn default() -> Self {
        Self {
            disks: true,
            cells: true,
            density: false,
            temperature: false,
        }
    }
}

impl Overlays {
    /// Names for the URL, in order.
    pub const NAMES: [&'static str; 4] = ["disks", "cells", "density", "temperature"];

    /// The layers as a comma-separated list (`disks,cells`), `none` when empty.
    pub fn to_list(self) -> String {
        let on = [self.disks, self.cells, self.density, self.temperature];
        let names: Vec<&str> = Self::NAMES
            .iter()
            .zip(on)
            .filter_map(|(n, on)| on.then_some(*n))
            .collect();
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(",")
        }
    }

    /// Parses [`Overlays::to_list`]'s format (names from [`Overlays::NAMES`], or `none`).
    pub fn from_list(text: &str) -> Result<Self, String> {
        let mut o = Self {
            disks: false,
            cells: false,
            density: false,
            temperature: false,
        };
        for name in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            match name {
                "none" => {}
                "disks" => o.disks = true,
                "cells" => o.cells = true,
                "density" => o.density = true,
                "temperature" => o.temperature = true,
                other => {
                    return Err(format!(
                        "'{other}' is not a layer (use {})",
                        Self::NAMES.join(", ")
                    ));
                }
            }
        }
        Ok(o)
    }
}

/// The layout of the central view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Layout {
    /// One box with the chosen overlays.
    #[default]
    Single,
    /// Velocity | temperature | density side by side (the paper's Fig. 2).
    Three,
}

/// A/B comparison: a second simulation with the same parameters except one key. Saved
/// as before it was typed (the key's name and the value as text, [`SavedAb`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "SavedAb", into = "SavedAb")]
pub struct AbConfig {
    /// Whether the second simulation runs.
    pub on: bool,
    /// The key B overrides.
    pub key: ParamKey,
    /// B's value for `key` (of the key's kind).
    pub value: ParamValue,
}

impl Default for AbConfig {
    /// Off; B would have elastic side walls (α_w = 1).
    fn default() -> Self {
        Self {
            on: false,
            key: ParamKey::AlphaW,
            value: ParamValue::Number(1.0),
        }
    }
}

/// The saved form of [`AbConfig`]: the key's name and the value as text. A saved pair
/// that no longer parses loads as the default, off.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SavedAb {
    on: bool,
    key: String,
    value: String,
}

impl Default for SavedAb {
    fn default() -> Self {
        AbConfig::default().into()
    }
}

impl From<AbConfig> for SavedAb {
    fn from(ab: AbConfig) -> Self {
        Self {
            on: ab.on,
            key: ab.key.name().to_owned(),
            value: ab.value.to_string(),
        }
    }
}

impl From<SavedAb> for AbConfig {
    fn from(saved: SavedAb) -> Self {
        match Setting::parse(&saved.key, &saved.value) {
            Ok(s) => Self {
                on: saved.on,
                key: s.key,
                value: s.value,
            },
            Err(_) => Self::default(),
        }
    }
}

/// Fields and plots.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FieldSettings {
    /// Side of a map cell, mm (default: 10).
    pub cell: f64,
    /// Averaging window, simulated s; 0 means cumulative (default: 0).
    pub window: f64,
    /// Simulated time between two field samples, s (default: 0.01).
    pub dt: f64,
    /// Height of the T(x), ν(x) cut, as a fraction of the box height (default: 0.1).
    pub cut: f64,
    /// Whether the plots are shown.
    pub plots: bool,
}

impl Default for FieldSettings {
    fn default() -> Self {
        Self {
            cell: 10.0,
            window: 0.0,
            dt: grainbox_measure::fields::DEFAULT_DT,
            cut: 0.1,
            plots: true,
        }
    }
}

/// Everything the user chose. Old saved states still load (`#[serde(default)]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Name of the scene the parameters started from.
    pub scene: String,
    /// The parameters (the last good value of every control).
    pub params: SimParams,
    /// Seed of the random numbers.
    pub seed: u64,
    /// Whether the simulation runs.
    pub running: bool,
    /// Speed.
    pub speed: Speed,
    /// Layers of the view.
    pub overlays: Overlays,
    /// Layout of the view.
    pub layout: Layout,
    /// A/B comparison.
    pub ab: AbConfig,
    /// Fields and plots.
    pub fields: FieldSettings,
    /// The accuracy view: standard-error maps and the target error.
    pub accuracy: AccuracySettings,
    /// Colour disks by speed (else plain).
    pub colour_by_speed: bool,
    /// Show the whole box (else the view is cut just above the gas:
    /// [`grainbox_measure::display`]).
    pub whole_box: bool,
    /// Disks followed with their trails, 0 to [`MAX_TRACERS`] (0: off; default:
    /// [`DEFAULT_TRACERS`]).
    pub tracers: usize,
    /// The step of the lesson being shown (index into [`super::lesson::STEPS`]; `None`:
    /// no lesson).
    pub lesson: Option<usize>,
    /// Presentation mode: the panel folds into a strip, the view and a few large
    /// readouts fill the screen.
    pub present: bool,
    /// The colour scale of the density and temperature maps.
    pub scale: MapScale,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            scene: DEFAULT_SCENE.to_owned(),
            params: scene_params(DEFAULT_SCENE).unwrap_or_default(),
            seed: DEFAULT_SEED,
            running: true,
            speed: Speed::default(),
            overlays: Overlays::default(),
            layout: Layout::default(),
            ab: AbConfig::default(),
            fields: FieldSettings::default(),
            accuracy: AccuracySettings::default(),
            colour_by_speed: false,
            whole_box: false,
            tracers: DEFAULT_TRACERS,
            lesson: None,
            present: false,
            scale: MapScale::Paper,
        }
    }
}

/// The parameters of the scene called `name`.
pub fn scene_params(name: &str) -> Option<SimParams> {
    scenes::find(name).map(|s| s.params)
}

impl Settings {
    /// The parameters B runs with: A's, with the A/B key overridden (`None` when A/B is
    /// off or the override is not valid).
    pub fn b_params(&self) -> Option<Result<SimParams, String>> {
        if !self.ab.on {
            return None;
        }
        let mut p = self.params;
        Some(
            p.set_value(self.ab.key, self.ab.value)
                .and_then(|()| p.validate())
                .map(|()| p)
                .map_err(|e| format!("B: {e}")),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlays_round_trip_through_text() {
        for bits in 0..16u8 {
            let o = Overlays {
                disks: bits & 1 != 0,
                cells: bits & 2 != 0,
                density: bits & 4 != 0,
                temperature: bits & 8 != 0,
            };
            assert_eq!(Overlays::from_list(&o.to_list()), Ok(o));
        }
        assert!(Overlays::from_list("disks,warp").is_err());
    }

    #[test]
    fn old_saved_state_still_loads() {
        let s: Settings = serde_json::from_str(r#"{"seed": 7, "gone_field": 1}"#).expect("loads");
        assert_eq!(s.seed, 7);
        assert_eq!(s.scene, DEFAULT_SCENE);
        let back: Settings =
            serde_json::from_str(&serde_json::to_string(&s).expect("saves")).expect("loads");
        assert_eq!(back, s);
    }

    /// eframe's storage, in memory.
    #[derive(Default)]
    struct Memory(std::collections::HashMap<String, String>);

    impl eframe::Storage for Memory {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }
        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.to_owned(), value);
        }
        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }
        fn flush(&mut self) {}
    }

    /// What eframe saved (RON) before gravity was a [`grainbox_core::Gravity`] and the A/B
    /// setting typed (commit 9a98c1a): g_eff set over a tilt, an A/B override of the tilt.
    const SAVED_9A98C1A: &str = r#"(scene:"experiment",params:(n:321,lx:175.0,ly:600.0,tilt:0.07,g_eff:Some(1234.5),freq:45.0,amp:1.85,alpha:0.9,alpha_w:0.7,alpha_b:1.0,wall_angle:0.0,base:piston,top:wall,tc:1e-5,v_el:0.1,init_t:Some(5000.0),friction:0.0,friction_dt:0.001),seed:7,running:true,speed:(max:false,factor:1.0,budget_ms:8.0),overlays:(disks:true,cells:true,density:false,temperature:false),layout:single,ab:(on:true,key:"tilt",value:"0.1"),fields:(cell:10.0,window:0.0,dt:0.01,cut:0.1,plots:true),accuracy:(stderr:false,target:0.02),colour_by_speed:false,whole_box:false)"#;

    #[test]
    fn settings_saved_by_older_versions_load_with_their_meaning() {
        let mut storage = Memory::default();
        eframe::Storage::set_string(&mut storage, eframe::APP_KEY, SAVED_9A98C1A.to_owned());
        let s: Settings = eframe::get_value(&storage, eframe::APP_KEY).expect("loads");
        assert_eq!(s.seed, 7);
        let p = s.params;
        assert_eq!(p.gravity, grainbox_core::Gravity::Fixed(1234.5));
        assert_eq!((p.n, p.init_t), (321, Some(5000.0)));
        assert_eq!(p.base, grainbox_core::BaseModel::Piston);
        assert_eq!(
            (s.ab.key, s.ab.value),
            (ParamKey::Tilt, ParamValue::Number(0.1))
        );
        let b = s.b_params().expect("on").expect("valid");
        assert_eq!(b.gravity, grainbox_core::Gravity::Tilt(0.1));
        // Saved again and loaded, nothing changes.
        eframe::set_value(&mut storage, eframe::APP_KEY, &s);
        let back: Settings = eframe::get_value(&storage, eframe::APP_KEY).expect("loads");
        assert_eq!(back, s);
    }

    #[test]
    fn an_a_b_setting_saves_as_text_and_loads_typed() {
        let ab: AbConfig =
            serde_json::from_str(r#"{"on": true, "key": "base", "value": "piston"}"#)
                .expect("loads");
        assert_eq!(ab.value, ParamValue::Base(grainbox_core::BaseModel::Piston));
        let text = serde_json::to_string(&ab).expect("saves");
        assert_eq!(text, r#"{"on":true,"key":"base","value":"piston"}"#);
        for gone in [r#"{"key": "warp"}"#, r#"{"on": true, "value": "x"}"#] {
            let ab: AbConfig = serde_json::from_str(gone).expect("loads");
            assert_eq!(ab, AbConfig::default(), "{gone}");
        }
    }

    #[test]
    fn b_overrides_one_key() {
        let mut s = Settings::default();
        assert!(s.b_params().is_none());
        s.ab.on = true;
        let b = s.b_params().expect("on").expect("valid");
        assert_eq!(b.alpha_w, 1.0);
        assert_eq!(b.n, s.params.n);
        s.ab.value = ParamValue::Number(7.0);
        assert!(s.b_params().expect("on").is_err());
    }
}
