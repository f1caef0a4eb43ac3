//! Friction during flight, dv/dt = −γ·v (beads rolling on the plate). Absent (and free)
//! unless γ > 0. Two ways to run it:
//! - **exact** (`friction_dt` = 0, the default): the drag is part of every flight, in
//!   closed form ([`crate::flight::drag`], through [`crate::flight::Flight`]); no events of its
//!   own, no re-prediction;
//! - **time-stepped** (`friction_dt` > 0): the paper's time-discretized MD, kept for
//!   comparison and as an accuracy knob: flights stay parabolas and every `dt` a system
//!   event multiplies all velocities by exp(−γ·dt) and re-predicts every disk (first
//!   order in γ·dt, and costly): the system [`crate::effects::FrictionTicker`]
//!   (`systems/friction_ticker.rs`).

/// How friction runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Friction {
    /// Exact linear drag in every flight.
    Exact {
        /// Rate γ, 1/s.
        gamma: f64,
    },
    /// The time-stepped ticker.
    Stepped {
        /// Rate γ, 1/s.
        gamma: f64,
        /// Tick, s.
        dt: f64,
        /// Velocity factor per tick, exp(−γ·dt).
        factor: f64,
    },
}

impl Friction {
    /// Friction at rate `gamma` (1/s): exact when `dt` is 0, else applied every `dt` s.
    pub fn new(gamma: f64, dt: f64) -> Self {
        if dt == 0.0 {
            Self::Exact { gamma }
        } else {
            Self::Stepped {
                gamma,
                dt,
                factor: libm::exp(-gamma * dt),
            }
        }
    }

    /// The rate γ, 1/s.
    pub fn gamma(&self) -> f64 {
        match *self {
            Self::Exact { gamma } | Self::Stepped { gamma, .. } => gamma,
        }
    }

    /// The drag rate flights see, 1/s: γ when exact, 0 when stepped.
    #[inline(always)]
    pub fn drag(&self) -> f64 {
        match *self {
            Self::Exact { gamma } => gamma,
            Self::Stepped { .. } => 0.0,
        }
    }
}
