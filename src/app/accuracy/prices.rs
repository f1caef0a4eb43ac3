//! What accuracy costs, as `grainbox bench accuracy` measured it: each preset's bias and
//! noise, and the cheapest setting for each target error. One source for the app's
//! preset labels, the bench's report and the README: the bench writes
//! `prices_table.rs` (`--prices src/app/accuracy/prices_table.rs`) with [`render`], and
//! the tests check that the file is what [`render`] makes of its own numbers, that the
//! presets measured are the presets the app has, and that the README quotes the same
//! table ([`markdown`]).
//!
//! The error is the bench's: the RMS of the relative L2 errors of the ν, T and u maps
//! against the exact model (no collapse guards), either on the setting's own cells (the
//! cell averages it reports) or against the exact fields on 2.5 mm cells (the detail a
//! coarser grid cannot show counts too). Noise falls as t^−β with the averaging time t,
//! β measured by the bench from its averaging-time rows (1/2 for independent samples;
//! less where the flow fluctuates slowly); bias does not fall.

use std::fmt::Write as _;

/// A preset's measured accuracy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PresetPrice {
    /// The preset's name ([`super::Preset::name`]).
    pub preset: &'static str,
    /// Cell side the bench measured, mm.
    pub cell: f64,
    /// Sampling interval the bench measured, s.
    pub dt: f64,
    /// The preset's averaging window, simulated s (0: cumulative): its maps hold at most
    /// this much averaging. The bench averages cumulatively; the window caps the time.
    pub window: f64,
    /// Bias of its maps on its own cells (fraction; ≤ 0 means none resolved).
    pub bias: f64,
    /// One-sigma upper error of `bias`.
    pub bias_err: f64,
    /// Bias against the exact fields (its cells' resolution included), fraction.
    pub resolution: f64,
    /// noise² × averaging time at the measured time [`Self::time`], s.
    pub noise_t: f64,
    /// The averaging time the bench measured, simulated s.
    pub time: f64,
    /// β of noise ∝ t^−β, measured (1/2 for independent samples).
    pub exponent: f64,
    /// CPU (= wall, on an idle core) seconds per simulated second, the event loop
    /// included.
    pub cost: f64,
}

/// How the noise falls with averaging: noise² = `noise2` after `at` (simulated or wall
/// seconds: one clock throughout), and noise ∝ t^−`exponent` from there. The one law of
/// the presets' labels, the bench's price table and its chart.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseLaw {
    /// noise² after `at`.
    pub noise2: f64,
    /// The time it was measured after, s.
    pub at: f64,
    /// β of noise ∝ t^−β (1/2 for independent samples).
    pub exponent: f64,
}

impl NoiseLaw {
    /// noise² after `t` s: noise2 × (at/t)^(2β).
    pub fn noise2_after(&self, t: f64) -> f64 {
        self.noise2 * (self.at / t).powf(2.0 * self.exponent)
    }

    /// The time, s, after which `bias2` + noise² falls to `target`² (∞ when the bias is
    /// at or above it).
    pub fn time_to(&self, target: f64, bias2: f64) -> f64 {
        let room = target * target - bias2;
        if room > 0.0 && self.noise2.is_finite() {
            self.at * (self.noise2 / room).powf(0.5 / self.exponent)
        } else {
            f64::INFINITY
        }
    }
}

impl PresetPrice {
    /// The preset's noise against simulated seconds of averaging.
    fn noise(&self) -> NoiseLaw {
        NoiseLaw {
            noise2: self.noise_t / self.time,
            at: self.time,
            exponent: self.exponent,
        }
    }

    /// The expected error after `t` simulated seconds of averaging, √(bias² + noise²(t)),
    /// t capped at the window.
    pub fn error_after(&self, t: f64) -> f64 {
        let t = if self.window > 0.0 {
            t.min(self.window)
        } else {
            t
        };
        (self.bias.max(0.0).powi(2) + self.noise().noise2_after(t)).sqrt()
    }

    /// Simulated seconds of averaging to reach `target` (∞ when the bias is above it).
    pub fn time_to(&self, target: f64) -> f64 {
        self.noise().time_to(target, self.bias.max(0.0).powi(2))
    }
}

/// The cheapest setting for a target, or the lowest floor when none reaches it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    /// The knob (`sample_dt_s`).
    pub knob: &'static str,
    /// Its value.
    pub value: f64,
    /// Wall seconds of averaging to the target (∞: unreachable).
    pub wall: f64,
    /// Simulated seconds of averaging to the target (∞: unreachable).
    pub time: f64,
    /// Its bias: the floor (fraction).
    pub floor: f64,
}

/// The price of one target error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetPrice {
    /// The target error, fraction.
    pub target: f64,
    /// The cheapest setting on the default 10 mm cells (their cell averages).
    pub cells: Choice,
    /// The cheapest setting against the exact fields (resolution counted).
    pub fields: Choice,
}

/// Everything the bench priced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prices {
    /// The presets, in [`super::Preset::ALL`]'s order.
    pub presets: [PresetPrice; 3],
    /// Targets 10, 5, 2 and 1 %.
    pub targets: [TargetPrice; 4],
}

/// The targets of the price table, fractions.
pub const TARGETS: [f64; 4] = [0.10, 0.05, 0.02, 0.01];

/// `v` to four significant digits (the measurements are not better); ±∞ and NaN stay.
pub fn round4(v: f64) -> f64 {
    if v.is_finite() {
        format!("{v:.3e}").parse().unwrap_or(v)
    } else {
        v
    }
}

/// Every number of `p` to four significant digits ([`round4`]): what `prices_table.rs`
/// holds, so the bench's report quotes exactly the app's numbers.
pub fn rounded(p: &Prices) -> Prices {
    let r = round4;
    let choice = |c: Choice| Choice {
        value: r(c.value),
        wall: r(c.wall),
        time: r(c.time),
        floor: r(c.floor),
        ..c
    };
    Prices {
        presets: p.presets.map(|q| PresetPrice {
            cell: r(q.cell),
            dt: r(q.dt),
            window: r(q.window),
            bias: r(q.bias),
            bias_err: r(q.bias_err),
            resolution: r(q.resolution),
            noise_t: r(q.noise_t),
            time: r(q.time),
            exponent: r(q.exponent),
            cost: r(q.cost),
            ..q
        }),
        targets: p.targets.map(|t| TargetPrice {
            target: r(t.target),
            cells: choice(t.cells),
            fields: choice(t.fields),
        }),
    }
}

/// A number as Rust source, to four significant digits (∞ as `f64::INFINITY`).
fn lit(v: f64) -> String {
    if v.is_infinite() {
        "f64::INFINITY".into()
    } else if v.is_nan() {
        "f64::NAN".into()
    } else {
        format!("{:?}", round4(v))
    }
}

/// The prices as the Rust source of `prices_table.rs`; `measured` says how and when.
pub fn render(measured: &str, p: &Prices) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "//! Generated by `grainbox bench accuracy --prices src/app/accuracy/prices_table.rs`;\n\
         //! do not edit (see `prices.rs`).\n\n\
         use super::prices::{{Choice, PresetPrice, Prices, TargetPrice}};\n\n\
         /// How and when the prices were measured.\n\
         pub const MEASURED: &str = {measured:?};\n\n\
         /// The prices.\n\
         pub const PRICES: Prices = Prices {{\n    presets: ["
    );
    for q in &p.presets {
        let _ = writeln!(
            s,
            "        PresetPrice {{\n            preset: {:?},\n            cell: {},\n            \
             dt: {},\n            window: {},\n            bias: {},\n            bias_err: {},\n            resolution: {},\n            \
             noise_t: {},\n            time: {},\n            exponent: {},\n            cost: {},\n        }},",
            q.preset,
            lit(q.cell),
            lit(q.dt),
            lit(q.window),
            lit(q.bias),
            lit(q.bias_err),
            lit(q.resolution),
            lit(q.noise_t),
            lit(q.time),
            lit(q.exponent),
            lit(q.cost)
        );
    }
    s.push_str("    ],\n    targets: [\n");
    let choice = |c: &Choice| {
        format!(
            "Choice {{\n                knob: {:?},\n                value: {},\n                \
             wall: {},\n                time: {},\n                floor: {},\n            }}",
            c.knob,
            lit(c.value),
            lit(c.wall),
            lit(c.time),
            lit(c.floor)
        )
    };
    for t in &p.targets {
        let _ = writeln!(
            s,
            "        TargetPrice {{\n            target: {},\n            cells: {},\n            \
             fields: {},\n        }},",
            lit(t.target),
            choice(&t.cells),
            choice(&t.fields)
        );
    }
    s.push_str("    ],\n};\n");
    s
}

/// "4.2 %" for a fraction.
pub fn pct(x: f64) -> String {
    if !x.is_finite() {
        "–".into()
    } else if x.abs() >= 0.1 {
        format!("{:.0} %", 100.0 * x)
    } else {
        format!("{:.1} %", 100.0 * x)
    }
}

/// A bias for people: "3.1 ± 0.4 %" when resolved, "< 0.8 %" (its one-sigma bound) when
/// not.
pub fn bias_text(bias: f64, err: f64) -> String {
    if bias > 2.0 * err {
        format!("{:.1} ± {:.1} %", 100.0 * bias, 100.0 * err)
    } else {
        format!("< {:.1} %", 100.0 * (bias.max(0.0) + err))
    }
}

/// Seconds for people: "0.8 s", "35 s", "12 min".
pub fn seconds(s: f64) -> String {
    if !s.is_finite() {
        "–".into()
    } else if s < 10.0 {
        format!("{s:.1} s")
    } else if s < 600.0 {
        format!("{s:.0} s")
    } else {
        format!("{:.0} min", s / 60.0)
    }
}

/// A number as short text: up to 4 significant digits, 1e-4 for small ones.
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" || v.abs() < 1e-3 {
        format!("{v:e}")
    } else {
        s.to_string()
    }
}

/// "`sample_dt_s` = 0.1: 12 s wall (400 s simulated)" or "unreachable: bias floor 7.8 %
/// (`grid_mm` = 5)".
pub fn choice_text(c: &Choice) -> String {
    let value = short(c.value);
    if c.wall.is_finite() {
        format!(
            "`{}` = {value}: {} ({} simulated)",
            c.knob,
            seconds(c.wall),
            seconds(c.time)
        )
    } else {
        format!(
            "unreachable: bias floor {} (`{}` = {value})",
            pct(c.floor),
            c.knob
        )
    }
}

/// The price table and the presets' prices in Markdown (accuracy.md and the README).
pub fn markdown(p: &Prices) -> String {
    let mut s = String::new();
    s.push_str(
        "| target error | cheapest on 10 mm cells (their averages) | cheapest against the exact fields (resolution counted) |\n\
         | --- | --- | --- |\n",
    );
    for t in &p.targets {
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            pct(t.target),
            choice_text(&t.cells),
            choice_text(&t.fields)
        );
    }
    s.push_str(
        "\n| preset | cells | sampling | averaging | bias on its cells | against the exact fields | error after 10 s | after 60 s | CPU s per simulated s |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for q in &p.presets {
        let _ = writeln!(
            s,
            "| {} | {} mm | {} ms | {} | {} | {} | {} | {} | {:.3} |",
            q.preset,
            short(q.cell),
            short(1e3 * q.dt),
            if q.window > 0.0 {
                format!("{} s window", short(q.window))
            } else {
                "cumulative".to_owned()
            },
            bias_text(q.bias, q.bias_err),
            pct(q.resolution),
            pct(q.error_after(10.0)),
            pct(q.error_after(60.0)),
            q.cost
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::super::Preset;
    use super::super::prices_table::{MEASURED, PRICES};
    use super::*;

    #[test]
    fn the_table_is_what_the_bench_writes() {
        assert_eq!(
            render(MEASURED, &PRICES),
            include_str!("prices_table.rs"),
            "prices_table.rs is not render()'s: regenerate it with `grainbox bench accuracy \
             --prices src/app/accuracy/prices_table.rs`"
        );
    }

    #[test]
    fn the_presets_priced_are_the_apps() {
        for (q, p) in PRICES.presets.iter().zip(Preset::ALL) {
            let k = p.knobs();
            assert_eq!(
                (q.preset, q.cell, q.dt, q.window),
                (p.name(), k.cell, k.dt, k.window)
            );
            assert!(q.noise_t > 0.0 && q.cost > 0.0, "{q:?}");
        }
        for (t, target) in PRICES.targets.iter().zip(TARGETS) {
            assert_eq!(t.target, target);
        }
    }

    #[test]
    fn the_docs_quote_the_same_prices() {
        let doc = include_str!("../../../docs/accuracy-and-effects.md");
        let table = markdown(&PRICES);
        assert!(
            doc.contains(&table),
            "docs/accuracy-and-effects.md does not quote the price table:\n{table}"
        );
    }

    #[test]
    fn noise_falls_as_measured_and_the_bias_stays() {
        let p = PresetPrice {
            preset: "x",
            cell: 10.0,
            dt: 0.01,
            window: 0.0,
            bias: 0.03,
            bias_err: 0.005,
            resolution: 0.1,
            noise_t: 0.0016 * 40.0,
            time: 40.0,
            exponent: 0.5,
            cost: 0.02,
        };
        // 4 % noise after 40 s on a 3 % bias: 5 %.
        assert!((p.error_after(40.0) - 0.05).abs() < 1e-12);
        assert!((p.time_to(0.05) - 40.0).abs() < 1e-9);
        assert!(p.time_to(0.03).is_infinite());
        assert!(p.time_to(0.02).is_infinite());
        // Slower than 1/√t: 4 % at 40 s, 4 % × 4^−0.4 at 160 s.
        let slow = PresetPrice { exponent: 0.4, ..p };
        let n160 = 0.04 * 4f64.powf(-0.4);
        assert!((slow.error_after(160.0) - (0.03f64.powi(2) + n160 * n160).sqrt()).abs() < 1e-12);
        let e = slow.error_after(160.0);
        assert!((slow.time_to(e) - 160.0).abs() < 1e-6);
        let w = PresetPrice { window: 20.0, ..p };
        assert_eq!(w.error_after(60.0), p.error_after(20.0));
        assert_eq!(bias_text(0.03, 0.005), "3.0 ± 0.5 %");
        assert_eq!(bias_text(0.003, 0.005), "< 0.8 %");
        let c = Choice {
            knob: "grid_mm",
            value: 5.0,
            wall: f64::INFINITY,
            time: f64::INFINITY,
            floor: 0.078,
        };
        assert_eq!(
            choice_text(&c),
            "unreachable: bias floor 7.8 % (`grid_mm` = 5)"
        );
    }
}
