//! Built-in scenes: named parameter sets from the paper, each with a short explanation
//! for the classroom. A scene is data; `v0-scan` also lists the members of its sweep.
//! The benchmarks' parameter sets ([`paper_scene`], [`dense_elastic`]) live here too.

use crate::params::{BaseModel, Gravity, SimParams};

/// A named parameter set.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Short name used on the command line and in URLs (e.g. `experiment`).
    pub name: &'static str,
    /// Two sentences for the classroom: what to look at and why.
    pub description: &'static str,
    /// The parameters.
    pub params: SimParams,
    /// For sweeps: one parameter set per member, with a label (empty for single runs).
    pub members: Vec<(String, SimParams)>,
}

fn scene(name: &'static str, description: &'static str, params: SimParams) -> Scene {
    Scene {
        name,
        description,
        params,
        members: Vec::new(),
    }
}

/// The v0² values (mm²/s²) of the `v0-scan` sweep (amplitude 1.85 mm, frequency varied).
pub const V0_SCAN_V0SQ: &[f64] = &[2.0e4, 5.0e4, 1.0e5, 1.5e5, 2.5e5];
/// The g_eff values (mm/s²) of the `v0-scan` sweep.
pub const V0_SCAN_G: &[f64] = &[150.0, 350.0, 1000.0];

/// Friction rate of the `*-rolling` scenes, 1/s: beads rolling on the plate. An estimate,
/// not a measurement of this setup: a rolling-resistance coefficient μ_r ~ 1e-3 to 1e-2
/// (steel on a polymer plate) decelerates a bead by μ_r·g ≈ 10–100 mm/s², which at the
/// beads' typical 300 mm/s is a linear rate of 0.03–0.3 /s; the upper end. (Fitting γ to
/// the experiment's T_max/v0² instead asks for γ ≈ 12 /s, which piles the gas into a dense
/// layer on the piston, unlike the experiment: docs/accuracy-and-effects.md.)
pub const ROLLING_FRICTION: f64 = 0.3;

/// Bead-piston restitution of the `*-rolling` scenes: the piston is Plexiglas, taken as
/// dissipative as the polycarbonate walls (α_w = 0.7); not measured.
pub const ROLLING_ALPHA_B: f64 = 0.7;

/// A box of the paper's width series: `lx` mm wide with 2.78 layers at rest
/// (N·σ/lx = 2.78: N = 500, 1000, 2000, 4000 for lx = 180 … 1440 mm), otherwise the
/// experiment's parameters.
pub fn width_series(lx: f64) -> SimParams {
    SimParams {
        lx,
        n: (lx * 1000.0 / 360.0).round() as usize,
        ..SimParams::default()
    }
}

/// The paper scene of the benchmarks (`grainbox bench core`, `bench effects`): the width
/// series' N = 2000 disks in a 720 mm wide box, the `width-720` scene.
pub fn paper_scene() -> SimParams {
    width_series(720.0)
}

/// Dense elastic disks without gravity at packing fraction `nu` in a square box, heated
/// to T = 10⁴ mm²/s² (the event loop's benchmark: only disk-disk collisions and cell
/// crossings).
pub fn dense_elastic(n: usize, nu: f64) -> SimParams {
    let side = (n as f64 * std::f64::consts::PI / 4.0 / nu).sqrt();
    SimParams {
        n,
        lx: side,
        ly: side,
        gravity: Gravity::Fixed(0.0),
        alpha: 1.0,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        init_t: Some(1.0e4),
        ..SimParams::default()
    }
}

/// Every built-in scene, in display order.
pub fn all() -> Vec<Scene> {
    let base = SimParams::default();
    let width = width_series;
    let mut scan = scene(
        "v0-scan",
        "Fig. 4: the roll width against the driving strength v0² for several gravities \
         (lx = 720 mm, N = 2000). Stronger shaking widens the rolls, more slowly at high v0².",
        width(720.0),
    );
    scan.params.n = 2000;
    for &g in V0_SCAN_G {
        for &v0sq in V0_SCAN_V0SQ {
            let mut p = scan.params;
            p.gravity = Gravity::Fixed(g);
            // v0² = (A 2π f)²/2  ⇒  f = sqrt(2 v0²)/(2π A).
            p.freq = (2.0 * v0sq).sqrt() / (2.0 * std::f64::consts::PI * p.amp);
            scan.members.push((format!("g={g}_v0sq={v0sq}"), p));
        }
    }
    vec![
        scene(
            "experiment",
            "The paper's experiment (Fig. 2A): 1000 beads on a plane tilted by 0.05 rad, shaken \
             at 45 Hz. Dissipative side walls (α_w = 0.7) cool the gas at the sides, so it \
             sinks there and rises in the middle: two convection rolls.",
            base,
        ),
        scene(
            "inclined-walls",
            "Fig. 2B: the same gas between side walls leaning 12° inwards (a 300 mm tall \
             cell). A small change of shape changes the flow a lot: look for one roll \
             instead of two.",
            SimParams {
                wall_angle: 12.0,
                ly: 300.0,
                ..base
            },
        ),
        scene(
            "experiment-rolling",
            "The experiment's own conditions: the beads are shaken by the real base, a \
             piston at 45 Hz and 1.85 mm (α_b = 0.7), and roll on the plate, which slows \
             them between collisions (friction γ = 0.3 /s). Compare with `experiment`, \
             the paper's simulation model.",
            SimParams {
                base: BaseModel::Piston,
                alpha_b: ROLLING_ALPHA_B,
                friction: ROLLING_FRICTION,
                ..base
            },
        ),
        scene(
            "inclined-walls-rolling",
            "Fig. 2B under the experiment's own conditions (piston, rolling friction): does \
             the single roll of the experiment appear, and does it turn both ways in a long \
             run?",
            SimParams {
                base: BaseModel::Piston,
                alpha_b: ROLLING_ALPHA_B,
                friction: ROLLING_FRICTION,
                wall_angle: 12.0,
                ly: 300.0,
                ..base
            },
        ),
        scene(
            "elastic-walls",
            "The experiment with perfectly elastic side walls (α_w = 1): at this low gravity \
             nothing cools the sides, and the convection rolls vanish.",
            SimParams {
                alpha_w: 1.0,
                ..base
            },
        ),
        scene(
            "elastic-grains",
            "Elastic grains (α = 1) but dissipative walls (α_w = 0.7): the walls alone are \
             enough to drive the two rolls.",
            SimParams { alpha: 1.0, ..base },
        ),
        scene(
            "width-180",
            "Fig. 3: a 180 mm wide box with 2.78 layers at rest (N = 500). Compare the roll \
             width with the wider boxes.",
            width(180.0),
        ),
        scene(
            "width-360",
            "Fig. 3: a 360 mm wide box with 2.78 layers at rest (N = 1000).",
            width(360.0),
        ),
        scene(
            "width-720",
            "Fig. 3: a 720 mm wide box with 2.78 layers at rest (N = 2000).",
            width(720.0),
        ),
        scene(
            "width-1440",
            "Fig. 3: a 1440 mm wide box with 2.78 layers at rest (N = 4000).",
            width(1440.0),
        ),
        scan,
        scene(
            "equilibrium",
            "Everything elastic, heated by a thermal base: the gas reaches equilibrium — the \
             same temperature everywhere, density falling exponentially with height, no flow.",
            SimParams {
                n: 300,
                alpha: 1.0,
                alpha_w: 1.0,
                ..base
            },
        ),
    ]
}

/// The scene called `name`.
pub fn find(name: &str) -> Option<Scene> {
    all().into_iter().find(|s| s.name == name)
}

/// Names of all scenes, comma-separated (for error messages).
pub fn names() -> String {
    all().iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_benchmark_scenes_are_what_they_say() {
        let paper = find("width-720").expect("a scene").params;
        assert_eq!(paper_scene(), paper);
        assert_eq!((paper.n, paper.lx), (2000, 720.0));
        let dense = dense_elastic(1000, 0.5);
        let nu = dense.n as f64 * std::f64::consts::PI / 4.0 / (dense.lx * dense.ly);
        assert!((nu - 0.5).abs() < 1e-12, "ν = {nu}");
        assert_eq!(dense.g_eff(), 0.0);
        assert!(dense.validate().is_ok());
    }
}
