//! The collapse guards: the TC model (Luding & McNamara 1998) and an elastic-velocity
//! threshold, applied to every dissipative contact (disks, side walls, piston), and the
//! speed below which a contact with a support is a resting contact.

/// Shortest hop, s, when tc = 0: the floor of [`CollapseGuard::hop_speed`],
/// [`CollapseGuard::rest_speed`] and [`CollapseGuard::floor_speed`]. The default tc, below
/// the collision times of the scenes (≥ 1e-4 s), and far above the 1 ns hops that stopped
/// the clock of a disk sliding down a wall with tc = 0.
pub const MIN_HOP: f64 = 1e-5;

/// Parameters of the guards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollapseGuard {
    /// A contact of a disk that collided less than `tc` ago is elastic, s.
    pub tc: f64,
    /// A contact with normal impact speed below `v_el` is elastic, mm/s.
    pub v_el: f64,
    /// Whether any contact of the scene dissipates (then `v_el` also bounds the rest
    /// speed: slower contacts are elastic, so they never slow down below it on their own).
    pub dissipative: bool,
}

impl CollapseGuard {
    /// Guards with TC time `tc` (s) and threshold `v_el` (mm/s); 0 switches one off.
    /// `dissipative`: some restitution of the scene is below 1.
    pub fn new(tc: f64, v_el: f64, dissipative: bool) -> Self {
        Self {
            tc,
            v_el,
            dissipative,
        }
    }

    /// Whether any guard is on.
    pub fn is_active(&self) -> bool {
        self.tc > 0.0 || self.v_el > 0.0
    }

    /// Whether a contact with impact speed `vn` (mm/s), `since` s after the last
    /// collision, must be elastic.
    #[inline(always)]
    pub fn protects(&self, vn: f64, since: f64) -> bool {
        since < self.tc || vn < self.v_el
    }

    /// The thermal wall's least normal speed (mm/s) against gravity `push` (mm/s²): the
    /// speed whose hop lasts tc (at least [`MIN_HOP`]). A draw below it (probability
    /// ~(speed/v0)²/2, 1e-9 in the paper's scene) is raised to it: a little energy in.
    #[inline]
    pub fn floor_speed(&self, push: f64) -> f64 {
        0.5 * push * self.tc.max(MIN_HOP)
    }

    /// The rest speed, mm/s, against gravity `g` (mm/s²): in a dissipative scene the speed
    /// whose hop lasts tc (at least [`MIN_HOP`]) and at least v_el (slower contacts are
    /// elastic, so they would never slow down below it on their own); 0 in an elastic one.
    /// A disk that its supports hold and that leaves a contact slower than this comes to
    /// rest.
    #[inline]
    pub fn rest_speed(&self, g: f64) -> f64 {
        if self.dissipative {
            self.hop_speed(g).max(self.v_el)
        } else {
            // Nothing dissipates: only a disk exactly at rest rests.
            0.0
        }
    }

    /// The hop guard, mm/s: the least normal speed a disk leaves a support with when an
    /// acceleration `push` (mm/s², > 0) presses it onto it and it does not come to rest
    /// (sliding down a leaning wall, off the top of another disk): the speed whose hop
    /// lasts tc (at least [`MIN_HOP`]). At most ½·speed² of energy goes in per hop, and the
    /// disk slides off in at most one event per tc instead of infinitely many.
    #[inline]
    pub fn hop_speed(&self, push: f64) -> f64 {
        0.5 * push * self.tc.max(MIN_HOP)
    }
}
