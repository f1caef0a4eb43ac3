//! The URL's query string ↔ [`Settings`], as pure functions (tested natively; the browser
//! glue is in `web.rs`).
//!
//! Keys: `scene`, `seed`, every parameter of the table ([`grainbox_core::params::SPECS`]),
//! and the view's `overlays`
//! (`disks,cells,density,temperature` or `none`), `layout` (`single`, `three`), `speed`
//! (a factor of real time or `max`), `paused` (`1`), `ab` (`key:value` or `off`), `cell`
//! (map cell, mm), `window` (averaging window, s; 0 = cumulative), `fields_dt` (field
//! sampling interval, s), `preset` (`quick`, `classroom`, `measurement`: sets `cell`,
//! `window`, `fields_dt` and `target` at once; those keys, if also given, win whatever
//! their order), `stderr` (`1`: the maps show standard errors), `target` (target
//! error, %), `box` (`gas`: the view is cut above the gas, the default; `whole`: the
//! whole box), `tracers` (disks followed with their trails, 0 to 50; 0: off), `lesson`
//! (a step of the lesson, 1 to 6, or `off`: like `scene`, it sets the parameters and
//! layers that the other keys then change), `present` (`1`: presentation mode) and `scale`
//! (the maps' colours: `paper`, `viridis` or `cividis`). A bad value is ignored with a
//! message; nothing else is affected.

use super::accuracy::{Preset, TARGET_RANGE};
use super::measure::DT_RANGE;
use super::state::{
    DEFAULT_SCENE, Layout, MAX_TRACERS, MapScale, Overlays, Settings, scene_params,
};
use grainbox_core::params::{PARAM_KEYS, ParamKind};
use grainbox_core::{ParamKey, ParamValue, Setting, SimParams, placement, scenes};

/// What a query string asked for: the settings to start with, and a message per value
/// that was ignored.
#[derive(Clone, Debug, PartialEq)]
pub struct UrlOutcome {
    /// The settings to start with.
    pub settings: Settings,
    /// One readable message per ignored value.
    pub messages: Vec<String>,
}

/// Splits `a=1&b=x%20y` (with or without the leading `?`) into decoded pairs, in order.
pub fn parse_query(query: &str) -> Vec<(String, String)> {
    query
        .trim_start_matches('?')
        .split('&')
        .filter(|part| !part.is_empty())
        .map(|part| match part.split_once('=') {
            Some((k, v)) => (decode(k), decode(v)),
            None => (decode(part), String::new()),
        })
        .collect()
}

/// Percent-decodes one query component (`+` is a space; bad escapes stay as written).
pub fn decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let hex = |b: u8| (b as char).to_digit(16).map(|d| d as u8);
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let escaped = match bytes.get(i..i + 3) {
            Some([b'%', hi, lo]) => hex(*hi).zip(hex(*lo)).map(|(h, l)| h * 16 + l),
            _ => None,
        };
        match (escaped, bytes[i]) {
            (Some(b), _) => {
                out.push(b);
                i += 3;
            }
            (None, b'+') => {
                out.push(b' ');
                i += 1;
            }
            (None, b) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Percent-encodes one query component (keeps letters, digits and `-._~,:`).
pub fn encode(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~,:".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The settings a query string asks for. An empty query keeps `saved` (the persisted
/// settings); any other query starts from its scene (default `experiment`) so that a
/// link shows the same thing to everyone. Each parameter value is parsed once, into a
/// typed [`Setting`]; together they must make parameters a simulation can start with
/// ([`placement::check`]: valid, and the disks fit): a refusal drops the key it names.
pub fn settings_from_query(query: &str, saved: &Settings) -> UrlOutcome {
    let pairs = parse_query(query);
    if pairs.is_empty() {
        return UrlOutcome {
            settings: saved.clone(),
            messages: Vec::new(),
        };
    }
    let mut messages = Vec::new();
    let mut s = Settings::default();
    let mut ignore = |key: &str, value: &str, why: &str| {
        messages.push(format!("URL: ignored {key}={value}: {why}"));
    };

    // The scene first: the parameters start from it.
    if let Some((_, name)) = pairs.iter().rev().find(|(k, _)| k == "scene") {
        match scene_params(name) {
            Some(p) => {
                s.scene = name.clone();
                s.params = p;
            }
            None => ignore(
                "scene",
                name,
                &format!("no such scene (known: {})", scenes::names()),
            ),
        }
    }

    // A lesson step is a scene too (the other keys change it).
    if let Some((_, v)) = pairs.iter().rev().find(|(k, _)| k == "lesson") {
        match lesson_step(v.trim()) {
            Ok(None) => {}
            Ok(Some((k, step, p))) => {
                s.scene = step.scene.to_owned();
                s.params = p;
                s.overlays = step.overlays;
                s.lesson = Some(k);
            }
            Err(why) => ignore("lesson", v, &why),
        }
    }

    // Then the preset: explicit field keys override it, wherever they are.
    if let Some((_, name)) = pairs.iter().rev().find(|(k, _)| k == "preset") {
        match Preset::from_name(name.trim()) {
            Some(p) => p.apply(&mut s.fields, &mut s.accuracy),
            None => ignore("preset", name, &format!("use {}", preset_names())),
        }
    }

    // Parameter keys, each parsed once (the last of a key wins), with the text as given.
    let mut sets: Vec<(Setting, &str)> = Vec::new();
    for (key, value) in &pairs {
        match ParamKey::from_name(key) {
            Some(k) => match k.parse(value) {
                Ok(v) => {
                    sets.retain(|(s, _)| s.key != k);
                    sets.push((Setting::new(k, v), value));
                }
                Err(e) => ignore(key, value, &e.message),
            },
            None => {
                if let Err(why) = apply_view_key(&mut s, key, value) {
                    ignore(key, value, &why);
                }
            }
        }
    }

    // Together they must make parameters a simulation starts with: drop offenders one at
    // a time (a setting that cannot apply, or the one the check names; a "does not fit"
    // names `n`, so when `n` was not given, the last setting that changes the room).
    let base = s.params;
    loop {
        let mut p = base;
        let check = sets
            .iter()
            .enumerate()
            .try_for_each(|(i, (set, _))| p.apply(*set).map_err(|e| (Some(i), e)))
            .and_then(|()| placement::check(&p).map_err(|e| (None, e)));
        let (at, e) = match check {
            Ok(()) => {
                s.params = p;
                break;
            }
            Err(failed) => failed,
        };
        if sets.is_empty() {
            // The scene itself cannot start (cannot happen for built-in scenes).
            messages.push(format!("URL: {e}"));
            s.params = SimParams::default();
            break;
        }
        let named = |f: &dyn Fn(&Setting) -> bool| sets.iter().rposition(|(s, _)| f(s));
        let at = at
            .or_else(|| named(&|s| s.key.name() == e.key))
            .or_else(|| named(&|s| s.key.spec().room))
            .unwrap_or(sets.len() - 1);
        let (set, text) = sets.remove(at);
        ignore(set.key.name(), text, &e.to_string());
    }
    UrlOutcome {
        settings: s,
        messages,
    }
}

/// Applies one of the view keys (`seed`, `overlays`, …); `scene` was handled already.
fn apply_view_key(s: &mut Settings, key: &str, value: &str) -> Result<(), String> {
    let v = value.trim();
    match key {
        "scene" | "preset" | "lesson" => {}
        "present" => {
            s.present = match v {
                "1" | "true" | "yes" | "" => true,
                "0" | "false" | "no" => false,
                _ => return Err("use 1 or 0".into()),
            }
        }
        "seed" => {
            s.seed = v
                .parse()
                .map_err(|_| format!("'{v}' is not a whole number ≥ 0"))?;
        }
        "overlays" => s.overlays = Overlays::from_list(v)?,
        "layout" => {
            s.layout = match v {
                "single" => Layout::Single,
                "three" => Layout::Three,
                _ => return Err("use single or three".into()),
            }
        }
        "speed" => {
            if v == "max" {
                s.speed.max = true;
            } else {
                let k: f64 = v
                    .parse()
                    .map_err(|_| format!("'{v}' is neither a number nor max"))?;
                if !(k > 0.0 && k <= 1e4) {
                    return Err("must be in (0, 10000]".into());
                }
                s.speed.max = false;
                s.speed.factor = k;
            }
        }
        "paused" => s.running = !matches!(v, "1" | "true" | "yes" | ""),
        "ab" => {
            if v == "off" || v.is_empty() {
                s.ab.on = false;
            } else {
                let (k, val) = v
                    .split_once(':')
                    .ok_or("use key:value, e.g. ab=alpha_w:1, or off")?;
                let set = Setting::parse(k, val).map_err(|e| e.to_string())?;
                s.ab.on = true;
                s.ab.key = set.key;
                s.ab.value = set.value;
            }
        }
        "cell" => {
            let c: f64 = v.parse().map_err(|_| format!("'{v}' is not a number"))?;
            if !(1.0..=200.0).contains(&c) {
                return Err("must be in [1, 200] mm".into());
            }
            s.fields.cell = c;
        }
        "window" => {
            let w: f64 = v.parse().map_err(|_| format!("'{v}' is not a number"))?;
            if !(0.0..=1e4).contains(&w) {
                return Err("must be in [0, 10000] s (0 = cumulative)".into());
            }
            s.fields.window = w;
        }
        "fields_dt" => {
            let dt: f64 = v.parse().map_err(|_| format!("'{v}' is not a number"))?;
            let (lo, hi) = DT_RANGE;
            if !(lo..=hi).contains(&dt) {
                return Err(format!("must be in [{lo}, {hi}] s"));
            }
            s.fields.dt = dt;
        }
        "stderr" => {
            s.accuracy.stderr = match v {
                "1" | "true" | "yes" | "" => true,
                "0" | "false" | "no" => false,
                _ => return Err("use 1 or 0".into()),
            }
        }
        "box" => {
            s.whole_box = match v {
                "whole" => true,
                "gas" => false,
                _ => return Err("use gas or whole".into()),
            }
        }
        "scale" => {
            s.scale = MapScale::from_name(v).ok_or_else(|| {
                let names: Vec<&str> = MapScale::ALL.iter().map(|m| m.name()).collect();
                format!("use {}", names.join(", "))
            })?;
        }
        "tracers" => {
            let n: usize = v
                .parse()
                .map_err(|_| format!("'{v}' is not a whole number ≥ 0"))?;
            if n > MAX_TRACERS {
                return Err(format!("must be 0 to {MAX_TRACERS}"));
            }
            s.tracers = n;
        }
        "target" => {
            let pct: f64 = v.parse().map_err(|_| format!("'{v}' is not a number"))?;
            let (lo, hi) = (100.0 * TARGET_RANGE.0, 100.0 * TARGET_RANGE.1);
            if !(lo..=hi).contains(&pct) {
                return Err(format!("must be in [{lo}, {hi}] %"));
            }
            s.accuracy.target = pct / 100.0;
        }
        _ => {
            return Err(format!(
                "unknown key (known: scene, seed, {}, overlays, layout, speed, paused, ab, \
                 cell, window, fields_dt, preset, stderr, target, box, tracers, lesson, \
                 present, scale)",
                PARAM_KEYS.join(", ")
            ));
        }
    }
    Ok(())
}

/// The lesson step `text` names (1 to the number of steps; `off` or `0`: none), with its
/// index and parameters.
fn lesson_step(
    text: &str,
) -> Result<Option<(usize, &'static super::lesson::Step, SimParams)>, String> {
    let steps = &super::lesson::STEPS;
    if matches!(text, "off" | "0" | "") {
        return Ok(None);
    }
    let k: usize = text
        .parse()
        .ok()
        .filter(|k| (1..=steps.len()).contains(k))
        .ok_or_else(|| format!("use a step from 1 to {}, or off", steps.len()))?;
    let step = &steps[k - 1];
    let p = step.params()?;
    Ok(Some((k - 1, step, p)))
}

/// The preset names, for messages ("quick, classroom, measurement").
fn preset_names() -> String {
    Preset::ALL.map(Preset::name).join(", ")
}

/// The query string (without `?`) that reproduces `s`: scene and seed always, then only
/// what differs from the scene and from the default view.
pub fn query_from_settings(s: &Settings) -> String {
    let mut parts = vec![
        format!("scene={}", encode(&s.scene)),
        format!("seed={}", s.seed),
    ];
    let scene = scene_params(&s.scene)
        .or_else(|| scene_params(DEFAULT_SCENE))
        .unwrap_or_default();
    for key in ParamKey::ALL {
        let (now, was) = (s.params.value(key), scene.value(key));
        // Of `tilt` and `g_eff`, only the one that decides: the other reads `auto`.
        let handed_over =
            now == ParamValue::Auto && matches!(key.spec().kind, ParamKind::Either(_));
        if now != was && !handed_over {
            parts.push(format!("{}={}", key.name(), encode(&now.to_string())));
        }
    }
    let d = Settings::default();
    if s.overlays != d.overlays {
        parts.push(format!("overlays={}", s.overlays.to_list()));
    }
    if s.layout != d.layout {
        parts.push("layout=three".to_owned());
    }
    if s.speed.max {
        parts.push("speed=max".to_owned());
    } else if s.speed.factor != d.speed.factor {
        parts.push(format!("speed={}", s.speed.factor));
    }
    if !s.running {
        parts.push("paused=1".to_owned());
    }
    if s.whole_box {
        parts.push("box=whole".to_owned());
    }
    if s.ab.on {
        let (key, value) = (s.ab.key.name(), s.ab.value.to_string());
        parts.push(format!("ab={}:{}", encode(key), encode(&value)));
    }
    let knobs = |s: &Settings| {
        (
            s.fields.cell,
            s.fields.window,
            s.fields.dt,
            s.accuracy.target,
        )
    };
    match Preset::matching(&s.fields, &s.accuracy) {
        Some(p) if knobs(s) != knobs(&d) => parts.push(format!("preset={}", p.name())),
        _ => {
            if s.fields.cell != d.fields.cell {
                parts.push(format!("cell={}", s.fields.cell));
            }
            if s.fields.window != d.fields.window {
                parts.push(format!("window={}", s.fields.window));
            }
            if s.fields.dt != d.fields.dt {
                parts.push(format!("fields_dt={}", s.fields.dt));
            }
            if s.accuracy.target != d.accuracy.target {
                // Rounded to 1e-6 %, so that 10 % reads "10", not "10.000000000000002".
                let pct = (1e8 * s.accuracy.target).round() / 1e6;
                parts.push(format!("target={pct}"));
            }
        }
    }
    if s.accuracy.stderr {
        parts.push("stderr=1".to_owned());
    }
    if s.tracers != d.tracers {
        parts.push(format!("tracers={}", s.tracers));
    }
    if let Some(k) = s.lesson {
        parts.push(format!("lesson={}", k + 1));
    }
    if s.present {
        parts.push("present=1".to_owned());
    }
    if s.scale != d.scale {
        parts.push(format!("scale={}", s.scale.name()));
    }
    parts.join("&")
}

/// Least wall time between two URL rewrites, s (browsers throttle `replaceState`).
pub const URL_WRITE_INTERVAL: f64 = 0.3;

/// Decides when the page URL should follow the controls: at most every
/// [`URL_WRITE_INTERVAL`], and once more after the last change.
#[derive(Clone, Debug, Default)]
pub struct UrlFollower {
    written: Option<String>,
    last_write: f64,
}

impl UrlFollower {
    /// The query written last.
    pub fn written(&self) -> Option<&str> {
        self.written.as_deref()
    }

    /// The query to write now, if `query` differs from the last one written and the
    /// interval has passed (`now` in wall s).
    pub fn update(&mut self, query: &str, now: f64) -> Option<String> {
        if self.written.as_deref() == Some(query) {
            return None;
        }
        if self.written.is_some() && now - self.last_write < URL_WRITE_INTERVAL {
            return None;
        }
        self.written = Some(query.to_owned());
        self.last_write = now;
        Some(query.to_owned())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbox_core::Gravity;

    fn from(query: &str) -> UrlOutcome {
        settings_from_query(query, &Settings::default())
    }

    #[test]
    fn parses_and_decodes_pairs() {
        assert_eq!(
            parse_query("?a=1&b=x%20y+z&&c"),
            vec![
                ("a".into(), "1".into()),
                ("b".into(), "x y z".into()),
                ("c".into(), String::new())
            ]
        );
        assert_eq!(decode("100%"), "100%");
        assert_eq!(decode("%zz%41"), "%zzA");
        assert_eq!(decode(&encode("a b&c=é")), "a b&c=é");
    }

    #[test]
    fn the_issue_example_is_honoured() {
        let out = from("?scene=experiment&n=500&alpha_w=0.5&tilt=0.08");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        let p = out.settings.params;
        assert_eq!((p.n, p.alpha_w, p.gravity), (500, 0.5, Gravity::Tilt(0.08)));
        assert_eq!(out.settings.scene, "experiment");
    }

    #[test]
    fn every_param_key_is_accepted() {
        for key in PARAM_KEYS {
            let value = SimParams::default().get(key).expect("known");
            let out = from(&format!("{key}={}", encode(&value)));
            assert!(out.messages.is_empty(), "{key}: {:?}", out.messages);
        }
    }

    #[test]
    fn bad_values_are_ignored_with_a_message() {
        let out = from("n=banana&alpha_w=7&tilt=0.08&warp=9&scene=nowhere&seed=-1");
        let p = out.settings.params;
        assert_eq!(p.n, SimParams::default().n);
        assert_eq!(p.alpha_w, SimParams::default().alpha_w);
        assert_eq!(
            p.gravity,
            Gravity::Tilt(0.08),
            "the good value still applies"
        );
        let all = out.messages.join("\n");
        for needle in [
            "n=banana",
            "alpha_w=7",
            "warp=9",
            "scene=nowhere",
            "seed=-1",
        ] {
            assert!(all.contains(needle), "no message about {needle}: {all}");
        }
        assert_eq!(out.messages.len(), 5, "{all}");
    }

    #[test]
    fn keys_are_validated_together_not_one_by_one() {
        // wall_angle = 12 alone is impossible in a 600 mm tall box, with ly = 300 it fits.
        let out = from("wall_angle=12&ly=300");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        assert_eq!(out.settings.params.wall_angle, 12.0);
        // Without ly it is dropped, with a message naming it.
        let out = from("wall_angle=12");
        assert_eq!(out.settings.params.wall_angle, 0.0);
        assert!(out.messages[0].contains("wall_angle=12"));
    }

    #[test]
    fn a_layout_refusal_drops_the_key_it_names() {
        let out = from("n=200000&alpha=0.5");
        assert_eq!(out.settings.params.n, 1000);
        assert_eq!(out.settings.params.alpha, 0.5);
        assert_eq!(out.messages.len(), 1, "{:?}", out.messages);
        assert!(
            out.messages[0].contains("ignored n=200000: n: 200000 disks do not fit"),
            "{:?}",
            out.messages
        );
        // A box too narrow for the scene's 2000 disks: the refusal is the box's, not n's.
        let out = from("scene=width-720&lx=2&alpha=0.5");
        assert_eq!(out.settings.params.lx, 720.0);
        assert_eq!(out.settings.params.alpha, 0.5);
        assert_eq!(out.messages.len(), 1, "{:?}", out.messages);
        assert!(
            out.messages[0].contains("ignored lx=2: n: 2000 disks do not fit"),
            "{:?}",
            out.messages
        );
    }

    #[test]
    fn tilt_and_g_eff_select_gravity_in_the_order_given() {
        let out = from("g_eff=1500&tilt=0.08");
        assert_eq!(out.settings.params.gravity, Gravity::Tilt(0.08));
        let out = from("tilt=0.08&g_eff=1500");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        assert_eq!(out.settings.params.gravity, Gravity::Fixed(1500.0));
        let q = query_from_settings(&out.settings);
        assert!(q.ends_with("&g_eff=1500"), "only the key that decides: {q}");
        // An older link's g_eff=auto ("from the tilt") still reads.
        let out = from("tilt=0.1&g_eff=auto");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        assert_eq!(out.settings.params.gravity, Gravity::Tilt(0.1));
    }

    #[test]
    fn empty_query_keeps_the_saved_settings() {
        let saved = Settings {
            seed: 99,
            ..Settings::default()
        };
        assert_eq!(settings_from_query("", &saved).settings, saved);
        assert_eq!(settings_from_query("?", &saved).settings, saved);
    }

    /// A value of `key` other than `scene`'s, as [`SimParams::get`] writes it.
    fn other_value(key: &str, scene: &SimParams) -> String {
        let text = scene.get(key).expect("known key");
        match (key, text.parse::<f64>()) {
            ("base", _) => "piston".into(),
            ("top", _) => "open".into(),
            ("rest", _) => "off".into(),
            ("n", _) => (scene.n - 1).to_string(),
            (_, Ok(0.0)) => "0.5".into(),
            (_, Ok(v)) => (0.9 * v).to_string(),
            (_, Err(_)) => "1234".into(), // "auto"
        }
    }

    /// Every key of the query away from its default at once, so that a key that is not
    /// written, or not read back, fails the round trip.
    #[test]
    fn settings_round_trip_through_the_query() {
        let scene = scene_params("inclined-walls").expect("scene");
        let mut s = Settings {
            scene: "inclined-walls".into(),
            params: scene,
            ..Settings::default()
        };
        for key in PARAM_KEYS {
            s.params.set(key, &other_value(key, &scene)).expect("valid");
        }
        assert!(s.params.validate().is_ok(), "{:?}", s.params.validate());
        for key in PARAM_KEYS {
            assert_ne!(s.params.get(key), scene.get(key), "{key} did not change");
        }
        s.seed = 42;
        s.overlays.density = true;
        s.layout = Layout::Three;
        s.speed.factor = 2.5;
        s.running = false;
        s.ab.on = true;
        s.ab.value = ParamValue::Number(0.9);
        s.fields.cell = 12.5;
        s.fields.window = 5.0;
        s.fields.dt = 0.004;
        s.accuracy.target = 0.03;
        s.accuracy.stderr = true;
        s.whole_box = true;
        s.tracers = 17;
        let q = query_from_settings(&s);
        assert!(q.starts_with("scene=inclined-walls&seed=42"), "{q}");
        assert!(q.contains("box=whole"), "{q}");
        let back = from(&q);
        assert!(back.messages.is_empty(), "{q}: {:?}", back.messages);
        assert_eq!(back.settings, s, "{q}");
    }

    /// Each parameter key alone, away from the scene's value: read from the query, and
    /// written back.
    #[test]
    fn every_param_key_moves_the_parameter_it_names() {
        let scene = Settings::default().params;
        for key in PARAM_KEYS {
            let value = other_value(key, &scene);
            let out = from(&format!("{key}={}", encode(&value)));
            assert!(out.messages.is_empty(), "{key}: {:?}", out.messages);
            assert_eq!(out.settings.params.get(key), Some(value.clone()), "{key}");
            let q = query_from_settings(&out.settings);
            assert!(
                q.contains(&format!("{key}={}", encode(&value))),
                "{key}: {q}"
            );
        }
    }

    #[test]
    fn the_url_follows_changes_but_not_too_often() {
        let mut f = UrlFollower::default();
        assert_eq!(f.update("a=1", 0.0).as_deref(), Some("a=1"));
        assert_eq!(f.update("a=1", 0.1), None, "unchanged");
        assert_eq!(f.update("a=2", 0.1), None, "too soon");
        assert_eq!(f.update("a=3", 0.2), None, "too soon");
        assert_eq!(
            f.update("a=3", 0.5).as_deref(),
            Some("a=3"),
            "the last change lands"
        );
    }

    #[test]
    fn accuracy_keys_round_trip() {
        let out = from("preset=classroom&stderr=1");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        let s = &out.settings;
        assert!(s.accuracy.stderr);
        assert_eq!(
            Preset::matching(&s.fields, &s.accuracy),
            Some(Preset::Classroom)
        );
        let q = query_from_settings(s);
        assert!(
            q.contains("preset=classroom") && q.contains("stderr=1"),
            "{q}"
        );
        assert!(!q.contains("cell="), "the preset stands for its knobs: {q}");
        assert_eq!(from(&q).settings, *s);

        // A knob given besides the preset wins, before or after it.
        for q in ["cell=15&preset=quick", "preset=quick&cell=15"] {
            let s = from(q).settings;
            assert_eq!(s.fields.cell, 15.0, "{q}");
            assert_eq!(s.fields.window, Preset::QuickLook.knobs().window, "{q}");
            let back = query_from_settings(&s);
            assert_eq!(from(&back).settings, s, "{back}");
        }

        let mut s = Settings::default();
        s.fields.dt = 0.005;
        s.accuracy.target = 0.015;
        let q = query_from_settings(&s);
        assert!(
            q.contains("fields_dt=0.005") && q.contains("target=1.5"),
            "{q}"
        );
        assert_eq!(from(&q).settings, s);
    }

    #[test]
    fn bad_accuracy_values_are_ignored_with_a_message() {
        let out = from("preset=perfect&stderr=maybe&target=0&fields_dt=5&cell=12");
        let d = Settings::default();
        assert_eq!(out.settings.fields.dt, d.fields.dt);
        assert_eq!(out.settings.accuracy, d.accuracy);
        assert_eq!(
            out.settings.fields.cell, 12.0,
            "the good value still applies"
        );
        let all = out.messages.join("\n");
        for needle in ["preset=perfect", "stderr=maybe", "target=0", "fields_dt=5"] {
            assert!(all.contains(needle), "no message about {needle}: {all}");
        }
        assert_eq!(out.messages.len(), 4, "{all}");
    }

    #[test]
    fn tracer_counts_are_read_and_bad_ones_ignored() {
        assert_eq!(from("tracers=0").settings.tracers, 0);
        let out = from("tracers=50");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        assert_eq!(out.settings.tracers, 50);
        assert_eq!(
            query_from_settings(&out.settings),
            "scene=experiment&seed=1&tracers=50"
        );
        for bad in ["51", "-1", "many", "2.5"] {
            let out = from(&format!("tracers={bad}&alpha_w=0.5"));
            assert_eq!(out.settings.tracers, Settings::default().tracers, "{bad}");
            assert_eq!(out.settings.params.alpha_w, 0.5, "the rest applies");
            assert_eq!(out.messages.len(), 1, "{:?}", out.messages);
            assert!(
                out.messages[0].contains(&format!("tracers={bad}")),
                "{:?}",
                out.messages
            );
        }
    }

    #[test]
    fn a_lesson_step_sets_its_scene_and_layers_and_round_trips() {
        let out = from("lesson=3&present=1");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        let s = &out.settings;
        assert_eq!(s.lesson, Some(2));
        assert!(s.present);
        assert_eq!(s.scene, super::super::lesson::STEPS[2].scene);
        assert!(s.overlays.temperature);
        assert_eq!(from(&query_from_settings(s)).settings, *s);
        // Step 4 changes its scene (the tilt); another key given besides wins.
        let out = from("lesson=4&alpha_w=0.5");
        let p = out.settings.params;
        assert_eq!((p.alpha, p.alpha_w), (1.0, 0.5));
        assert_eq!(p.gravity, Gravity::Tilt(0.14));
        let back = query_from_settings(&out.settings);
        assert_eq!(from(&back).settings, out.settings, "{back}");
        for bad in ["7", "zero", "-1"] {
            let out = from(&format!("lesson={bad}&present=maybe&seed=3"));
            assert_eq!(out.settings.lesson, None, "{bad}");
            assert!(!out.settings.present);
            assert_eq!(out.settings.seed, 3, "the rest applies");
            let all = out.messages.join("\n");
            assert!(all.contains(&format!("lesson={bad}")), "{all}");
            assert!(all.contains("present=maybe"), "{all}");
            assert_eq!(out.messages.len(), 2, "{all}");
        }
    }

    #[test]
    fn the_map_scale_is_read_and_a_bad_one_ignored() {
        let out = from("scale=cividis");
        assert!(out.messages.is_empty(), "{:?}", out.messages);
        assert_eq!(out.settings.scale, MapScale::Cividis);
        assert_eq!(
            query_from_settings(&out.settings),
            "scene=experiment&seed=1&scale=cividis"
        );
        let out = from("scale=rainbow&seed=4");
        assert_eq!(out.settings.scale, MapScale::Paper);
        assert_eq!(out.settings.seed, 4, "the rest applies");
        assert_eq!(out.messages.len(), 1, "{:?}", out.messages);
        assert!(
            out.messages[0].contains("scale=rainbow"),
            "{:?}",
            out.messages
        );
        assert!(
            out.messages[0].contains("paper, viridis, cividis"),
            "{:?}",
            out.messages
        );
    }

    #[test]
    fn default_settings_make_a_short_query() {
        assert_eq!(
            query_from_settings(&Settings::default()),
            "scene=experiment&seed=1"
        );
    }
}
