//! [`Gravity`]: where the effective gravity g_eff comes from, a tilted plane or a number.

use super::G_EARTH;

/// Where the effective gravity g_eff (along −y) comes from. Exactly one of the two ways
/// holds; the keys `tilt` and `g_eff` each select theirs (see [`super::SPECS`]), so
/// setting one never quietly overrides the other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gravity {
    /// Beads rolling on a plane tilted by θ rad: g_eff = (5/7)·9810·sin θ (the
    /// experiment; 5/7 because a rolling bead keeps part of its energy in its spin).
    Tilt(f64),
    /// g_eff given directly, mm/s² (the paper's simulations).
    Fixed(f64),
}

impl Gravity {
    /// The most a tilt gives (θ = π/2), mm/s².
    pub const MOST_TILTED: f64 = 5.0 / 7.0 * G_EARTH;

    /// Effective gravity, mm/s².
    pub fn g_eff(self) -> f64 {
        match self {
            Self::Tilt(theta) => 5.0 / 7.0 * G_EARTH * libm::sin(theta),
            Self::Fixed(g) => g,
        }
    }

    /// The tilt, rad, that gives `g_eff` mm/s² (`None` where no tilt does: below 0 or
    /// above [`Gravity::MOST_TILTED`]).
    pub fn tilt_for(g_eff: f64) -> Option<f64> {
        (0.0..=Self::MOST_TILTED)
            .contains(&g_eff)
            .then(|| libm::asin(g_eff / Self::MOST_TILTED))
    }

    /// The same g_eff from a tilt (`None` where no tilt gives it).
    pub fn as_tilt(self) -> Option<Self> {
        match self {
            Self::Tilt(_) => Some(self),
            Self::Fixed(g) => Self::tilt_for(g).map(Self::Tilt),
        }
    }

    /// The same g_eff, given directly.
    pub fn as_fixed(self) -> Self {
        Self::Fixed(self.g_eff())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn either_way_gives_the_same_gravity() {
        let tilted = Gravity::Tilt(0.05);
        assert!((tilted.g_eff() - 350.2).abs() < 0.05, "{}", tilted.g_eff());
        let fixed = tilted.as_fixed();
        assert_eq!(fixed, Gravity::Fixed(tilted.g_eff()));
        let back = fixed.as_tilt().expect("a tilt gives it");
        assert!((back.g_eff() - tilted.g_eff()).abs() < 1e-9);
        assert_eq!(
            Gravity::Fixed(9810.0).as_tilt(),
            None,
            "more than a tilt gives"
        );
        assert_eq!(Gravity::tilt_for(0.0), Some(0.0));
        assert_eq!(Gravity::tilt_for(-1.0), None);
    }
}
