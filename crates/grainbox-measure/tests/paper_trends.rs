//! The paper's convection trends (Pontuale et al., Powders & Grains 2017), measured on
//! the simulation with the fields and convection analysis. Each CI test takes a few
//! seconds; the `#[ignore]`d variants run the full scans, print tables and check the
//! trends that only the full ranges show (about 5 min in release on 2 cores;
//! `scripts/test` runs them in its step of long tests:
//! `cargo test --release -p grainbox-measure --test paper_trends -- --ignored --nocapture`).

use grainbox_core::{Gravity, SimParams, Simulation, scenes};
use grainbox_measure::analysis::{Convection, SideFlow, convection};
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};

fn scene(name: &str) -> SimParams {
    scenes::find(name).expect("scene").params
}

/// Warm-up, then fields over `time` simulated seconds.
fn measure(p: SimParams, seed: u64, warmup: f64, time: f64) -> (Fields, Convection) {
    let mut sim = Simulation::new(p, seed).expect("valid parameters");
    sim.advance(warmup);
    let mut sampler = FieldSampler::new(&sim, FieldConfig::default());
    let t = sim.time() + time;
    sim.run(t, u64::MAX, &mut sampler);
    let f = sampler.fields();
    let c = convection(&f, sim.geometry());
    (f, c)
}

fn no_convection(c: &Convection, what: &str) {
    let (i2, i2_err) = c.intensity_sq;
    assert!(
        i2 < 3.0 * i2_err,
        "{what}: intensity² {i2} ± {i2_err} should be at the noise floor"
    );
    assert_eq!(c.cells, 0, "{what}: rolls at {:?}", c.roll_centres);
    assert!(c.cell_width.is_nan());
}

#[test]
fn dissipative_walls_make_two_rolls_sinking_along_the_walls() {
    let p = scene("experiment");
    let (f, c) = measure(p, 1, 15.0, 60.0);
    assert_eq!(c.cells, 2, "rolls at {:?}", c.roll_centres);
    assert_eq!(c.side_flow, SideFlow::Down);
    assert_eq!(c.side_flow_left, SideFlow::Down);
    assert_eq!(c.side_flow_right, SideFlow::Down);
    let mid = 0.5 * p.lx;
    assert!(c.roll_centres[0].0 < mid && c.roll_centres[1].0 > mid);
    assert!(c.symmetry > 0.7, "symmetry {}", c.symmetry);
    assert!(
        c.intensity > 10.0 * c.intensity_err,
        "{} ± {}",
        c.intensity,
        c.intensity_err
    );
    // Two rolls spanning the width: each centre between 1/10 and 1/2 of the width from
    // its wall.
    for w in [c.cell_width_left, c.cell_width_right] {
        assert!((0.1 * p.lx..0.5 * p.lx).contains(&w), "width {w}");
    }
    // Density and temperature vary along x: near the walls the gas is colder and
    // denser than in the middle (lowest 60 mm, where the gas is).
    let walls = [0, 1, f.nx - 2, f.nx - 1];
    let centre = [f.nx / 2 - 1, f.nx / 2];
    let (tw, tw_e) = f.band_mean(&f.temperature, &f.stderr_t, &walls, 60.0);
    let (tc, tc_e) = f.band_mean(&f.temperature, &f.stderr_t, &centre, 60.0);
    assert!(
        tc - tw > 5.0 * libm::hypot(tw_e, tc_e),
        "T at the walls {tw} ± {tw_e}, in the middle {tc} ± {tc_e}"
    );
    let (nw, nw_e) = f.band_mean(&f.nu, &f.stderr_nu, &walls, 60.0);
    let (nc, nc_e) = f.band_mean(&f.nu, &f.stderr_nu, &centre, 60.0);
    assert!(
        nw - nc > 5.0 * libm::hypot(nw_e, nc_e),
        "ν at the walls {nw} ± {nw_e}, in the middle {nc} ± {nc_e}"
    );
}

#[test]
fn elastic_walls_and_grains_do_not_convect() {
    // α = α_w = 1 with the thermal base: equilibrium, no flow at all.
    let p = SimParams {
        alpha: 1.0,
        alpha_w: 1.0,
        ..scene("experiment")
    };
    let (_, c) = measure(p, 2, 15.0, 60.0);
    no_convection(&c, "α = α_w = 1");
    // Elastic walls, inelastic grains, low gravity: the paper's suppressed convection.
    let (_, c) = measure(scene("elastic-walls"), 3, 15.0, 60.0);
    no_convection(&c, "α_w = 1, α = 0.9");
}

#[test]
fn elastic_grains_with_dissipative_walls_still_convect() {
    // At the scene's g = 350 mm/s² the elastic gas is hot and dilute and the rolls are
    // weak (≈ 4 mm/s: see `long_elastic_grains`); at g = 1000 mm/s² they are strong.
    let p = SimParams {
        gravity: Gravity::Fixed(1000.0),
        ..scene("elastic-grains")
    };
    let (_, c) = measure(p, 4, 15.0, 60.0);
    assert!(c.cells >= 2, "rolls at {:?}", c.roll_centres);
    assert_eq!(c.side_flow_left, SideFlow::Down);
    assert_eq!(c.side_flow_right, SideFlow::Down);
    assert!(
        c.intensity > 10.0 * c.intensity_err,
        "{} ± {}",
        c.intensity,
        c.intensity_err
    );
}

/// (α_w, intensity, error) for each α_w.
fn alpha_w_scan(values: &[f64], time: f64) -> Vec<(f64, f64, f64)> {
    values
        .iter()
        .enumerate()
        .map(|(k, &aw)| {
            let p = SimParams {
                alpha_w: aw,
                ..scene("experiment")
            };
            let (_, c) = measure(p, 10 + k as u64, 15.0, time);
            (aw, c.intensity, c.intensity_err)
        })
        .collect()
}

#[test]
fn intensity_falls_as_the_walls_become_elastic() {
    let scan = alpha_w_scan(&[0.5, 0.7, 0.8, 0.9, 1.0], 40.0);
    for pair in scan.windows(2) {
        let ((a0, i0, e0), (a1, i1, e1)) = (pair[0], pair[1]);
        assert!(
            i0 - i1 > 3.0 * libm::hypot(e0, e1),
            "intensity should fall from α_w = {a0} ({i0} ± {e0}) to {a1} ({i1} ± {e1})"
        );
    }
    // At α_w = 1 the intensity is at the noise floor.
    let (_, i, e) = scan[scan.len() - 1];
    assert!(i < 3.0 * e, "α_w = 1: {i} ± {e}");
}

/// The `experiment` scene at each g_eff of `gs` (mm/s²), all from `seed`.
fn gravity_scan(gs: &[f64], seed: u64, warmup: f64, time: f64) -> Vec<(f64, Convection)> {
    gs.iter()
        .map(|&g| {
            let p = SimParams {
                gravity: Gravity::Fixed(g),
                ..scene("experiment")
            };
            (g, measure(p, seed, warmup, time).1)
        })
        .collect()
}

#[test]
fn roll_width_shrinks_as_gravity_grows() {
    let scan = gravity_scan(&[350.0, 1000.0, 3000.0], 20, 10.0, 40.0);
    for (g, c) in &scan {
        assert_eq!(c.side_flow, SideFlow::Down, "g = {g}");
    }
    for pair in scan.windows(2) {
        let ((g0, c0), (g1, c1)) = (&pair[0], &pair[1]);
        let (w0, e0, w1, e1) = (
            c0.cell_width,
            c0.cell_width_err,
            c1.cell_width,
            c1.cell_width_err,
        );
        assert!(
            w0 - w1 > 3.0 * libm::hypot(e0, e1),
            "width should shrink from g = {g0} ({w0} ± {e0} mm) to {g1} ({w1} ± {e1} mm)"
        );
    }
}

#[test]
fn roll_width_grows_with_driving() {
    // The experiment's box at g = 350 mm/s², v0² from 5·10⁴ to 2.5·10⁵ mm²/s².
    let widths: Vec<(f64, f64, f64)> = [5.0e4f64, 2.5e5]
        .iter()
        .map(|&v0sq| {
            let mut p = scene("experiment");
            p.freq = (2.0 * v0sq).sqrt() / (2.0 * std::f64::consts::PI * p.amp);
            let (_, c) = measure(p, 30, 10.0, 40.0);
            (v0sq, c.cell_width, c.cell_width_err)
        })
        .collect();
    let ((v0, w0, e0), (v1, w1, e1)) = (widths[0], widths[1]);
    assert!(
        w1 - w0 > 3.0 * libm::hypot(e0, e1),
        "width should grow from v0² = {v0} ({w0} ± {e0} mm) to {v1} ({w1} ± {e1} mm)"
    );
}

// ----- Long variants: full scans with tables, and the trends only they can see -----
//
// Measured once each (release, seeds as in the code); the bounds are in the units of the
// analysis' own errors where it gives them.

/// Unweighted least-squares line through `points`: (intercept, slope).
fn line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    (my - slope * mx, slope)
}

/// The paper's linear fall of the intensity as α_w → 1, over α_w = 0.3–1. Measured: 53.3,
/// 40.9, 34.9, 28.5, 20.0, 16.2, 12.0, 5.3 and 2.9 ± 2.1 mm/s; each step down by ≥ 4σ up
/// to 0.95; for α_w ≤ 0.9 on the line I = 6.3 + 68.7·(1 − α_w) mm/s to within 1.6 mm/s
/// (3 % of I(0.3); not within the errors: χ²/dof = 9, a slight S-shape), then faster to
/// the noise floor at α_w = 1.
#[test]
#[ignore = "long: full α_w scan (≈ 1 min in release)"]
fn long_alpha_w_scan() {
    let values = [0.3, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 1.0];
    let scan = alpha_w_scan(&values, 300.0);
    println!("alpha_w  intensity(mm/s)  err");
    for (aw, i, e) in &scan {
        println!("{aw:7.2}  {i:15.2}  {e:.2}");
    }
    let points: Vec<(f64, f64)> = scan
        .iter()
        .filter(|p| p.0 <= 0.9)
        .map(|&(aw, i, _)| (1.0 - aw, i))
        .collect();
    let (icpt, slope) = line(&points);
    let worst = points
        .iter()
        .map(|&(x, i)| (i - icpt - slope * x).abs())
        .fold(0.0, f64::max);
    println!("α_w ≤ 0.9: I = {icpt:.2} + {slope:.1}·(1 − α_w), worst residual {worst:.2} mm/s");
    for pair in scan[..scan.len() - 1].windows(2) {
        let ((a0, i0, e0), (a1, i1, e1)) = (pair[0], pair[1]);
        assert!(
            i0 - i1 > 3.0 * libm::hypot(e0, e1),
            "from α_w = {a0} ({i0} ± {e0}) to {a1} ({i1} ± {e1})"
        );
    }
    assert!((60.0..78.0).contains(&slope), "slope {slope} mm/s");
    assert!(
        worst < 0.05 * scan[0].1,
        "not linear: residual {worst} mm/s"
    );
    let (_, i, e) = scan[scan.len() - 1];
    assert!(i < 3.0 * e, "α_w = 1: {i} ± {e}");
}

/// Elastic grains at the scene's own low gravity still convect, weakly: measured 3 rolls,
/// side flow down, 3.53 ± 0.48 mm/s (the short test needs g = 1000 mm/s² to see them).
#[test]
#[ignore = "long: elastic grains at the scene's low gravity (≈ 10 s in release)"]
fn long_elastic_grains() {
    let (_, c) = measure(scene("elastic-grains"), 4, 30.0, 400.0);
    println!(
        "elastic grains, g = 350: cells {} at {:?}, side flow {:?}, intensity {:.2} ± {:.2} mm/s",
        c.cells, c.roll_centres, c.side_flow, c.intensity, c.intensity_err
    );
    assert!(c.cells >= 2);
    assert_eq!(c.side_flow, SideFlow::Down);
    assert!(
        c.intensity > 5.0 * c.intensity_err && c.intensity < 8.0,
        "{} ± {} mm/s",
        c.intensity,
        c.intensity_err
    );
}

/// Over g_eff = 150–9810 mm/s² (the short test: 350–3000): two rolls at every g, the
/// width falling all the way (measured 40.1, 38.1, 34.8, 30.1, 20.1, 15.1, 11.1 mm; the
/// first step only 1.7σ), and the intensity rising to a maximum near g = 700 (37 mm/s)
/// and falling on both sides (7.0 at 150, 5.3 at 9810): a hot dilute gas and a thin
/// compressed layer both convect weakly.
#[test]
#[ignore = "long: gravity scan (≈ 2 min in release)"]
fn long_gravity_scan() {
    println!("g_eff  width(mm)  err  intensity  err  cells  side flow");
    let scan = gravity_scan(
        &[150.0, 200.0, 350.0, 700.0, 1500.0, 3000.0, 9810.0],
        40,
        30.0,
        200.0,
    );
    for (g, c) in &scan {
        println!(
            "{g:6.0}  {:8.1}  {:.1}  {:9.2}  {:.2}  {}  {:?}",
            c.cell_width, c.cell_width_err, c.intensity, c.intensity_err, c.cells, c.side_flow
        );
    }
    for (g, c) in &scan {
        assert_eq!(c.cells, 2, "g = {g}: rolls at {:?}", c.roll_centres);
        assert_eq!(c.side_flow, SideFlow::Down, "g = {g}");
    }
    for pair in scan.windows(2) {
        let ((g0, c0), (g1, c1)) = (&pair[0], &pair[1]);
        let (w0, w1) = (c0.cell_width, c1.cell_width);
        let e = libm::hypot(c0.cell_width_err, c1.cell_width_err);
        assert!(
            w1 < w0 + 2.0 * e,
            "width {w0} at g = {g0}, {w1} at g = {g1} (± {e})"
        );
    }
    let (first, last) = (&scan[0].1, &scan[scan.len() - 1].1);
    assert!(
        first.cell_width > 3.0 * last.cell_width,
        "width {} → {} mm",
        first.cell_width,
        last.cell_width
    );
    let (k, (g_max, top)) = scan
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.1.intensity.total_cmp(&b.1.1.intensity))
        .expect("a scan");
    assert!(
        (350.0..=1500.0).contains(g_max),
        "intensity peaks at g = {g_max}"
    );
    for c in [first, last] {
        assert!(
            c.intensity < 0.3 * top.intensity,
            "ends {} mm/s vs the peak {} mm/s (point {k})",
            c.intensity,
            top.intensity
        );
    }
}

/// At 2.78 layers at rest the paper finds the roll width independent of lx (180–1440).
/// Measured here: no rolls at lx = 180 (N = 500: intensity 0.5 ± 2.7 mm/s), a width in
/// proportion to the box at 360 and 720 (width/lx 0.22 ± 0.01 and 0.20 ± 0.004), and at
/// 1440 the width saturating: 183 ± 7 mm, 1.26 times that at 720 for twice the box.
#[test]
#[ignore = "long: box width at 2.78 layers (≈ 3 min in release)"]
fn long_width_series() {
    println!("lx  N  width(mm)  err  width/lx  intensity  err  cells");
    let series: Vec<(f64, Convection)> = ["width-180", "width-360", "width-720", "width-1440"]
        .iter()
        .map(|name| {
            let p = scene(name);
            let (_, c) = measure(p, 50, 30.0, 300.0);
            println!(
                "{:5.0} {:5} {:8.1} {:5.1} {:6.3} {:8.2} {:5.2} {}",
                p.lx,
                p.n,
                c.cell_width,
                c.cell_width_err,
                c.cell_width / p.lx,
                c.intensity,
                c.intensity_err,
                c.cells
            );
            (p.lx, c)
        })
        .collect();
    let [_, (l360, c360), (l720, c720), (_, c1440)] = &series[..] else {
        panic!("four boxes");
    };
    for c in [c360, c720, c1440] {
        assert_eq!(c.cells, 2, "rolls at {:?}", c.roll_centres);
        assert_eq!(c.side_flow, SideFlow::Down);
    }
    let width = |c: &Convection| (c.cell_width, c.cell_width_err);
    let ((w360, e360), (w720, e720), (w1440, e1440)) = (width(c360), width(c720), width(c1440));
    // In proportion up to lx = 720 …
    let (r360, r720) = (w360 / l360, w720 / l720);
    let e = libm::hypot(e360 / l360, e720 / l720);
    assert!(
        (r360 - r720).abs() < 3.0 * e,
        "width/lx {r360} and {r720} (± {e})"
    );
    // … then still growing, but by far less than the box.
    let e = libm::hypot(e720, e1440);
    assert!(w1440 - w720 > 3.0 * e, "width {w720} → {w1440} mm (± {e})");
    let e = libm::hypot(1.5 * e720, e1440);
    assert!(
        1.5 * w720 - w1440 > 3.0 * e,
        "width {w720} → {w1440} mm (± {e})"
    );
}
