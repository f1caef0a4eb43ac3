//! Initial placement: a triangular lattice as wide-spaced as the box allows, a random
//! subset of its sites, Maxwellian velocities. Works up to packing fractions ν ≈ 0.8; the
//! lattice melts within a few collisions per disk.

use crate::disk::Disk;
use crate::geometry::{BoxGeometry, RADIUS};
use crate::params::{BaseModel, ParamError, ParamKey, SimParams};
use crate::rng::SimRng;

/// Gap kept between disks and from the walls at placement, mm.
const MARGIN: f64 = 1e-6;
/// Spacing of the tightest lattice, mm: one diameter and the margins.
const TIGHT: f64 = 1.0 + 4.0 * MARGIN;

/// Lowest and highest centre heights a disk may be placed at, mm.
pub fn placement_band(p: &SimParams, geom: &BoxGeometry) -> (f64, f64) {
    let floor = if p.base == BaseModel::Piston {
        p.amp
    } else {
        0.0
    };
    (floor + RADIUS + MARGIN, geom.ly - RADIUS - MARGIN)
}

/// Lattice sites of spacing `a` that fit the box, row by row from the base.
fn sites(p: &SimParams, geom: &BoxGeometry, a: f64, limit: usize, out: &mut Vec<(f64, f64)>) {
    out.clear();
    let (y_lo, y_hi) = placement_band(p, geom);
    let dy = a * 3f64.sqrt() / 2.0;
    let mut row = 0usize;
    loop {
        let y = y_lo + row as f64 * dy;
        if y > y_hi {
            return;
        }
        let shift = if row % 2 == 1 { a / 2.0 } else { 0.0 };
        // First x that clears the left wall at this height (walls may lean).
        let x_start = geom.x_left(y) + (RADIUS + MARGIN) / libm::cos(libm::atan(geom.tan_lean));
        let mut k = 0usize;
        loop {
            let x = x_start + shift + k as f64 * a;
            if x > geom.x_right(y) {
                break;
            }
            if geom.contains(x, y, MARGIN * 0.5) {
                out.push((x, y));
                if out.len() >= limit {
                    return;
                }
            }
            k += 1;
        }
        row += 1;
    }
}

/// The most disks the box holds on a tight lattice (a practical capacity).
pub fn capacity(p: &SimParams, geom: &BoxGeometry) -> usize {
    let mut buf = Vec::new();
    sites(p, geom, TIGHT, usize::MAX, &mut buf);
    buf.len()
}

/// Whether `n` disks fit on the tight lattice (leaves its first sites in `buf`); an error
/// names `n` and says how many fit.
fn room(
    p: &SimParams,
    geom: &BoxGeometry,
    n: usize,
    buf: &mut Vec<(f64, f64)>,
) -> Result<(), ParamError> {
    sites(p, geom, TIGHT, n, buf);
    if buf.len() >= n {
        return Ok(());
    }
    let cap = capacity(p, geom);
    Err(ParamError::of(
        ParamKey::N,
        format!(
            "{n} disks do not fit in this {:.0} × {:.0} mm box: at most {cap} (packing \
             fraction {:.2})",
            p.lx,
            p.ly,
            cap as f64 * std::f64::consts::PI / 4.0 / geom.area()
        ),
    ))
}

/// Whether a simulation of `p` can start: `p` is valid and its `n` disks fit. Exactly
/// what [`crate::Simulation::new`] checks, for any seed, without building anything (the
/// seed only picks which sites are taken).
pub fn check(p: &SimParams) -> Result<(), ParamError> {
    p.validate()?;
    room(p, &BoxGeometry::new(p), p.n, &mut Vec::new())
}

/// `n` disks on the widest lattice that has room for them, with Maxwellian velocities at
/// the initial temperature; an error names `n` when they do not fit.
pub fn lattice(
    p: &SimParams,
    geom: &BoxGeometry,
    rng: &mut SimRng,
    n: usize,
) -> Result<Vec<Disk>, ParamError> {
    let mut buf = Vec::new();
    room(p, geom, n, &mut buf)?;
    // Widest spacing that still has n sites (bisection on the spacing).
    let (mut lo, mut hi) = (TIGHT, 2.0 * (p.lx + p.ly));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        sites(p, geom, mid, n, &mut buf);
        if buf.len() >= n {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    sites(p, geom, lo, usize::MAX, &mut buf);
    // A random subset of n sites (partial Fisher–Yates).
    for k in 0..n {
        let pick = k + rng.below(buf.len() - k);
        buf.swap(k, pick);
    }
    let sd = p.initial_temperature().sqrt();
    Ok(buf[..n]
        .iter()
        .map(|&(x, y)| {
            let (a, b) = rng.normal_pair();
            Disk::new(x, y, sd * a, sd * b, 0.0)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Simulation;

    #[test]
    fn check_says_what_starting_a_simulation_would() {
        let d = SimParams::default();
        for p in [
            d,
            SimParams { n: 200_000, ..d },
            SimParams { lx: 10.0, ..d },
            SimParams { alpha: 1.5, ..d },
            SimParams {
                base: BaseModel::Piston,
                amp: 10.0,
                ly: 40.0,
                n: 300,
                ..d
            },
        ] {
            let started = Simulation::new(p, 3).map(drop);
            assert_eq!(check(&p), started, "{p:?}");
        }
        assert!(check(&SimParams { n: 200_000, ..d }).is_err_and(|e| e.key == "n"));
    }
}
