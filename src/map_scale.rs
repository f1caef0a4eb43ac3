//! [`MapScale`]: which colour scale the density and temperature maps use. The paper's
//! (ν black → yellow, T black → red: [`crate::palette`]) is the default; viridis and
//! cividis (from the `colorous` crate, d3's scales) are perceptually uniform and can be
//! read with the common colour-vision deficiencies (cividis was designed to look nearly
//! the same to red–green colour-blind eyes as to others).

use serde::{Deserialize, Serialize};

/// A colour scale of the value maps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MapScale {
    /// The paper's: ν black → yellow, T black → red.
    #[default]
    Paper,
    /// Viridis: dark blue → green → yellow, for both maps.
    Viridis,
    /// Cividis: dark blue → grey → yellow, for both maps (colour-blind safe).
    Cividis,
}

impl MapScale {
    /// Every scale, in the order the panel lists them.
    pub const ALL: [Self; 3] = [Self::Paper, Self::Viridis, Self::Cividis];

    /// The name the URL (`scale=`) takes.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Viridis => "viridis",
            Self::Cividis => "cividis",
        }
    }

    /// The scale called `name` (one of the [`MapScale::name`]s).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// What the panel calls it.
    pub fn label(self) -> &'static str {
        match self {
            Self::Paper => "the paper's (black to yellow / red)",
            Self::Viridis => "viridis (colour-blind safe)",
            Self::Cividis => "cividis (colour-blind safe)",
        }
    }

    /// The colour at `s` in [0, 1] (clamped; NaN: the "no data" grey) of this scale, for
    /// a map whose paper colour at `s` is `paper(s)`.
    pub fn at(self, s: f64, paper: impl Fn(f64) -> [u8; 3]) -> [u8; 3] {
        if s.is_nan() {
            return crate::palette::NO_DATA;
        }
        let s = s.clamp(0.0, 1.0);
        let c = match self {
            Self::Paper => return paper(s),
            Self::Viridis => colorous::VIRIDIS.eval_continuous(s),
            Self::Cividis => colorous::CIVIDIS.eval_continuous(s),
        };
        [c.r, c.g, c.b]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative luminance of an sRGB colour (ITU-R BT.709 weights on linear light).
    fn luminance([r, g, b]: [u8; 3]) -> f64 {
        let lin = |c: u8| {
            let c = f64::from(c) / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b)
    }

    #[test]
    fn names_round_trip_and_the_paper_scale_is_the_papers() {
        for s in MapScale::ALL {
            assert_eq!(MapScale::from_name(s.name()), Some(s));
        }
        assert_eq!(MapScale::from_name("rainbow"), None);
        let red = |s: f64| [(255.0 * s) as u8, 0, 0];
        assert_eq!(MapScale::Paper.at(1.0, red), [255, 0, 0]);
        assert_eq!(MapScale::Cividis.at(f64::NAN, red), crate::palette::NO_DATA);
    }

    /// The colour-blind-safe scales get brighter all the way up (a value is read from
    /// the lightness alone, whatever hues an eye tells apart), from dark to light.
    #[test]
    fn the_safe_scales_rise_steadily_in_lightness() {
        for scale in [MapScale::Viridis, MapScale::Cividis] {
            let l: Vec<f64> = (0..=50)
                .map(|i| luminance(scale.at(f64::from(i) / 50.0, |_| [0, 0, 0])))
                .collect();
            assert!(l.windows(2).all(|w| w[1] > w[0]), "{scale:?}: {l:?}");
            assert!(
                l[0] < 0.05 && l[50] > 0.6,
                "{scale:?}: {} to {}",
                l[0],
                l[50]
            );
        }
    }
}
