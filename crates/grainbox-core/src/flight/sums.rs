//! The disks in flight's part of the gas's running sums (kinetic energy, vertical momentum,
//! height) and of their time integrals, moved on in closed form: on parabolas each sum is
//! a polynomial in time, under drag a combination of e^(−γt), τ and φ and their integrals
//! ([`super::drag`]). [`crate::observables`] adds the disks at rest.

use super::Flight;
use super::drag;

/// Sums over the disks in flight at one time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlightSums {
    /// Σ |v|²/2, mm²/s².
    pub kinetic: f64,
    /// Σ v_y, mm/s.
    pub momentum_y: f64,
    /// Σ y, mm.
    pub height: f64,
    /// Number of disks.
    pub n: f64,
}

/// The same sums `dt` s later, with the integrals over those `dt` s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlownSums {
    /// ∫ Σ|v|²/2 dt, mm²/s.
    pub kinetic_integral: f64,
    /// ∫ Σ y dt, mm·s.
    pub height_integral: f64,
    /// Σ |v|²/2 at the end, mm²/s².
    pub kinetic: f64,
    /// Σ v_y at the end, mm/s.
    pub momentum_y: f64,
    /// Σ y at the end, mm.
    pub height: f64,
}

impl Flight {
    /// The sums `sums` moved on by `dt` s of flight, with their integrals.
    #[inline]
    pub fn fly_sums(&self, sums: FlightSums, dt: f64) -> FlownSums {
        let FlightSums {
            kinetic: k,
            momentum_y: p,
            height: s,
            n,
        } = sums;
        let g = self.g;
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        if self.gamma != 0.0 {
            // Under drag v(s) = v·e^(−γs) − g·τ(s)·ŷ, y(s) = y + v_y·τ − g·φ: each sum is a
            // combination of e, τ, φ and their integrals.
            let z = self.gamma * dt;
            let (e, e1, e2) = drag::factors(z);
            let tau = dt * e1;
            let phi = dt2 * e2;
            // e1(2z) = (1 − e²)/(2z) = e1(z)·(1 + e)/2: no second exponential.
            let e1_twice = 0.5 * e1 * (1.0 + e);
            return FlownSums {
                kinetic_integral: k * dt * e1_twice - g * p * dt2 * drag::e_tau_e(z)
                    + 0.5 * n * g * g * dt3 * drag::e_tau2(z),
                height_integral: s * dt + p * phi - n * g * dt3 * drag::e_phi(z),
                kinetic: e * e * k - g * tau * e * p + 0.5 * n * g * g * tau * tau,
                momentum_y: e * p - n * g * tau,
                height: s + p * tau - n * g * phi,
            };
        }
        FlownSums {
            kinetic_integral: k * dt - 0.5 * g * p * dt2 + n * g * g * dt3 / 6.0,
            height_integral: s * dt + 0.5 * p * dt2 - n * g * dt3 / 6.0,
            kinetic: k - g * p * dt + 0.5 * n * g * g * dt2,
            momentum_y: p - n * g * dt,
            height: s + p * dt - 0.5 * n * g * dt2,
        }
    }
}
