//! Tracers follow the rolls: on the converged `experiment` a followed disk turns around
//! the nearer roll centre in that roll's sense, most tracers most of the time; between
//! elastic walls (α_w = 1) there is no preferred sense.

use grainbox_core::{SimParams, Simulation, scenes};
use grainbox_measure::analysis::convection;
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};
use grainbox_measure::tracers::{MAX_TRACERS, Tracers};

/// Length of one window over which a tracer's turning is summed, s.
const WINDOW: f64 = 10.0;

fn scene(name: &str) -> SimParams {
    scenes::find(name).expect("scene").params
}

/// The sense a roll turns in, from the averaged flow: the sign of the mass-weighted
/// angular momentum Σ N·(r × u) about `centre` over the valid cells nearer to it than to
/// any other centre (+1 counter-clockwise, y up).
fn sense(f: &Fields, centres: &[(f64, f64)], k: usize) -> f64 {
    let mut l = 0.0;
    for iy in 0..f.ny {
        for ix in 0..f.nx {
            let c = f.index(ix, iy);
            let (x, y) = (f.x[ix], f.y[iy]);
            if !f.valid[c] || nearest(centres, x, y) != k {
                continue;
            }
            let (cx, cy) = centres[k];
            l += f.number[c] * ((x - cx) * f.uy[c] - (y - cy) * f.ux[c]);
        }
    }
    l.signum()
}

fn nearest(centres: &[(f64, f64)], x: f64, y: f64) -> usize {
    let d = |&(cx, cy): &(f64, f64)| (x - cx) * (x - cx) + (y - cy) * (y - cy);
    (0..centres.len())
        .min_by(|&a, &b| d(&centres[a]).total_cmp(&d(&centres[b])))
        .unwrap_or(0)
}

/// The angle a tracer turned through around the nearer centre in each window of
/// [`WINDOW`] s, times that roll's sense (positive: turning with the roll), over all
/// tracers and windows. Steps between samples whose nearer centre differs count nothing.
fn turning(tracers: &Tracers, centres: &[(f64, f64)], senses: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for trail in tracers.trails() {
        let pts: Vec<_> = trail.points.iter().collect();
        let Some(first) = pts.first() else { continue };
        let (mut start, mut sum) = (first.t, 0.0);
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (ka, kb) = (nearest(centres, a.x, a.y), nearest(centres, b.x, b.y));
            if ka == kb {
                let (cx, cy) = centres[ka];
                let ta = libm::atan2(a.y - cy, a.x - cx);
                let tb = libm::atan2(b.y - cy, b.x - cx);
                let mut d = tb - ta;
                while d > std::f64::consts::PI {
                    d -= std::f64::consts::TAU;
                }
                while d < -std::f64::consts::PI {
                    d += std::f64::consts::TAU;
                }
                sum += d * senses[ka];
            }
            if b.t - start >= WINDOW - 1e-9 {
                out.push(sum);
                (start, sum) = (b.t, 0.0);
            }
        }
    }
    out
}

/// Settles `p` for 15 s, averages the fields for 40 s, then follows [`MAX_TRACERS`]
/// disks for `follow` s: the fields and the tracers.
fn run(p: SimParams, seed: u64, follow: f64) -> (Fields, Simulation, Tracers) {
    let mut sim = Simulation::new(p, seed).expect("valid");
    sim.advance(15.0);
    let mut fields = FieldSampler::new(&sim, FieldConfig::default());
    let t = sim.time() + 40.0;
    sim.run(t, u64::MAX, &mut fields);
    let mut tracers = Tracers::new(&sim, MAX_TRACERS, 0.01, follow + 1.0);
    let t = sim.time() + follow;
    sim.run(t, u64::MAX, &mut tracers);
    (fields.fields(), sim, tracers)
}

/// (share of windows turning with the roll, mean turning per window in turns, its
/// standard error).
fn summary(turns: &[f64]) -> (f64, f64, f64) {
    let n = turns.len() as f64;
    let with = turns.iter().filter(|&&d| d > 0.0).count() as f64 / n;
    let mean = turns.iter().sum::<f64>() / n;
    let var = turns.iter().map(|d| (d - mean) * (d - mean)).sum::<f64>() / (n - 1.0);
    let tau = std::f64::consts::TAU;
    (with, mean / tau, libm::sqrt(var / n) / tau)
}

#[test]
fn tracers_turn_with_the_rolls_and_without_them_at_elastic_walls() {
    let (f, sim, tracers) = run(scene("experiment"), 1, 60.0);
    let c = convection(&f, sim.geometry());
    assert_eq!(c.cells, 2, "rolls at {:?}", c.roll_centres);
    let centres = c.roll_centres.clone();
    let senses: Vec<f64> = (0..centres.len()).map(|k| sense(&f, &centres, k)).collect();
    // Sinking along the walls: the left roll turns counter-clockwise, the right one
    // clockwise.
    assert_eq!(senses, vec![1.0, -1.0], "centres {centres:?}");
    let turns = turning(&tracers, &centres, &senses);
    let (with, mean, err) = summary(&turns);
    eprintln!(
        "experiment: {} windows, {:.0} % with the roll, {mean:.2} ± {err:.2} turns per window",
        turns.len(),
        100.0 * with
    );
    assert!(
        turns.len() >= 5 * MAX_TRACERS / 2,
        "{} windows",
        turns.len()
    );
    assert!(with > 0.75, "only {:.0} % turn with the roll", 100.0 * with);
    assert!(mean > 5.0 * err, "{mean} ± {err} turns per window");

    // Elastic walls, the same box and roll positions: no preferred sense.
    let (_, _, tracers) = run(scene("elastic-walls"), 1, 60.0);
    let turns = turning(&tracers, &centres, &senses);
    let (with, mean, err) = summary(&turns);
    eprintln!(
        "elastic walls: {} windows, {:.0} % with the experiment's rolls, {mean:.2} ± {err:.2} turns",
        turns.len(),
        100.0 * with
    );
    assert!((0.35..0.65).contains(&with), "{:.0} %", 100.0 * with);
    assert!(mean.abs() < 3.0 * err, "{mean} ± {err} turns per window");
}
