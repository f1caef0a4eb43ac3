//! Correctness of the time-averaged fields (grainbox-measure's `fields`) and of the convection
//! analysis on a gas whose answer is known exactly: at equilibrium (everything elastic,
//! thermal base at T0 = v0²) T is uniform and equal to T0, the mean flow is zero and the
//! density is barometric, n(y) ∝ exp(−g·y/T0).

use grainbox_core::{NoSampler, ParamKey, SimParams, Simulation, scenes};
use grainbox_measure::analysis::{SideFlow, convection};
use grainbox_measure::fields::{
    Averaging, FieldConfig, FieldSampler, FieldSet, Fields, MIN_SAMPLES,
};

/// The `equilibrium` scene, warmed up to its steady state.
fn equilibrium(seed: u64, warmup: f64) -> Simulation {
    let p = scenes::find("equilibrium").expect("scene").params;
    let mut sim = Simulation::new(p, seed).expect("sim");
    sim.advance(warmup);
    sim
}

fn run(sim: &mut Simulation, sampler: &mut FieldSampler, dt: f64) {
    let t = sim.time() + dt;
    sim.run(t, u64::MAX, sampler);
}

/// Mean of z² over valid cells, z = (value − expected)/stderr.
fn chi2(f: &Fields, value: &[f64], se: &[f64], expected: impl Fn(usize) -> f64) -> (f64, usize) {
    let mut s = 0.0;
    let mut n = 0;
    for c in 0..f.nx * f.ny {
        if f.valid[c] && se[c] > 0.0 {
            let z = (value[c] - expected(c)) / se[c];
            s += z * z;
            n += 1;
        }
    }
    (s / n as f64, n)
}

#[test]
fn equilibrium_is_uniform_barometric_and_still() {
    let mut sim = equilibrium(11, 40.0);
    let t0 = sim.params().v0_sq();
    let g = sim.params().g_eff();
    let mut sampler = FieldSampler::new(&sim, FieldConfig::default());
    run(&mut sim, &mut sampler, 120.0);
    let f = sampler.fields();
    assert!((f.span - 120.0).abs() < 0.02, "span {}", f.span);
    assert!(f.valid_count() > 900, "valid cells: {}", f.valid_count());

    // The bounds below come from seeds 1–9 and 11 (this one): with honest errors from 19
    // batches, z is Student-t with 18 degrees of freedom and χ² = 18/16 = 1.125.
    //
    // T = T0 on average: measured T/T0 = 0.986–1.024 (the whole gas's temperature
    // wanders by ~1 % over 120 s), 0.991 here.
    let (mut tw, mut w) = (0.0, 0.0);
    for c in 0..f.nx * f.ny {
        if f.valid[c] {
            tw += f.number[c] * f.temperature[c];
            w += f.number[c];
        }
    }
    let t_mean = tw / w;
    assert!(
        (t_mean / t0 - 1.0).abs() < 0.03,
        "mass-weighted T/T0 = {}",
        t_mean / t0
    );
    // And uniform, within the stated errors: χ² about that mean measured 1.02–1.45 (1.17
    // here). About T0 itself the wandering adds to every cell alike (1.02–2.19).
    let (chi_t, n) = chi2(&f, &f.temperature, &f.stderr_t, |_| t_mean);
    assert!(
        (0.9..1.6).contains(&chi_t),
        "χ²(T) = {chi_t} over {n} cells"
    );

    // No mean flow: χ² measured 1.03–1.21 for u_x, 0.93–1.23 for u_y.
    let (chi_ux, _) = chi2(&f, &f.ux, &f.stderr_ux, |_| 0.0);
    let (chi_uy, _) = chi2(&f, &f.uy, &f.stderr_uy, |_| 0.0);
    assert!((0.85..1.35).contains(&chi_ux), "χ²(u_x) = {chi_ux}");
    assert!((0.85..1.35).contains(&chi_uy), "χ²(u_y) = {chi_uy}");

    // Barometric density: the slope of ln ν(y) (row means) is −g/T0.
    let (mut sy, mut sl, mut syy, mut syl, mut k) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for iy in 0..f.ny {
        let row: Vec<f64> = (0..f.nx)
            .map(|ix| f.nu[f.index(ix, iy)])
            .filter(|v| v.is_finite())
            .collect();
        let mean = row.iter().sum::<f64>() / row.len() as f64;
        let (y, l) = (f.y[iy], libm::log(mean));
        sy += y;
        sl += l;
        syy += y * y;
        syl += y * l;
        k += 1.0;
    }
    let slope = (k * syl - sy * sl) / (k * syy - sy * sy);
    let expected = -g / t0;
    assert!(
        (slope / expected - 1.0).abs() < 0.05,
        "d ln ν/dy = {slope}, barometric {expected}"
    );
    // Total number is conserved by the averaging.
    let total: f64 = f.number.iter().sum();
    assert!((total - sim.len() as f64).abs() < 1e-6 * total, "{total}");

    // The analysis sees no convection.
    let conv = convection(&f, sim.geometry());
    assert_eq!(conv.cells, 0, "{:?}", conv.roll_centres);
    assert_eq!(conv.side_flow, SideFlow::None);
    let (i2, i2_err) = conv.intensity_sq;
    assert!(i2.abs() < 3.0 * i2_err, "intensity² = {i2} ± {i2_err}");
    assert!(conv.cell_width.is_nan());
    // ψ vanishes on the walls and is noise elsewhere: χ²(ψ) ≈ 1, measured 0.70–1.89
    // (1.20 here; ψ integrates the flow, so its cells are far from independent).
    let (chi_psi, _) = chi2(&f, &conv.psi, &conv.stderr_psi, |_| 0.0);
    assert!((0.55..2.1).contains(&chi_psi), "χ²(ψ) = {chi_psi}");
}

#[test]
fn errors_shrink_with_time() {
    let mut sim = equilibrium(5, 20.0);
    let mut sampler = FieldSampler::new(&sim, FieldConfig::default());
    run(&mut sim, &mut sampler, 20.0);
    let short = sampler.fields();
    run(&mut sim, &mut sampler, 60.0);
    let long = sampler.fields();
    let (e1, e2) = (short.relative_error(), long.relative_error());
    // Four times the time: half the error (√4), with the noise of the error itself.
    let ratio = e2 / e1;
    assert!((0.35..0.7).contains(&ratio), "{e1} → {e2}: ratio {ratio}");
    let c1 = convection(&short, sim.geometry()).intensity_sq;
    let c2 = convection(&long, sim.geometry()).intensity_sq;
    assert!(c2.1 < c1.1, "intensity² {c1:?} → {c2:?}");
}

#[test]
fn invalid_cells_are_marked_not_guessed() {
    // Inclined walls: cells outside the walls have no area; a short run leaves the
    // dilute top with too few samples.
    let p = SimParams {
        wall_angle: 12.0,
        ly: 300.0,
        n: 400,
        ..scenes::find("equilibrium").expect("scene").params
    };
    let mut sim = Simulation::new(p, 3).expect("sim");
    sim.advance(2.0);
    let mut sampler = FieldSampler::new(&sim, FieldConfig::default());
    run(&mut sim, &mut sampler, 0.5);
    let f = sampler.fields();
    let geom = *sim.geometry();
    let mut outside = 0;
    let mut sparse = 0;
    for iy in 0..f.ny {
        for ix in 0..f.nx {
            let c = f.index(ix, iy);
            let (x, y) = (f.x[ix], f.y[iy]);
            if x + 0.5 * f.cell < geom.x_left(y - 0.5 * f.cell) {
                // Wholly outside the left wall.
                assert_eq!(f.open_area[c], 0.0);
                assert!(!f.valid[c]);
                assert!(f.nu[c].is_nan() && f.temperature[c].is_nan());
                outside += 1;
            }
            if f.valid[c] {
                assert!(f.samples[c] >= MIN_SAMPLES);
                assert!(f.temperature[c].is_finite() && f.stderr_t[c].is_finite());
                assert!(f.ux[c].is_finite() && f.stderr_u[c].is_finite());
            } else {
                assert!(f.temperature[c].is_nan() && f.ux[c].is_nan() && f.uy[c].is_nan());
                if f.area[c] > 0.0 {
                    sparse += 1;
                    // ν is still a measurement where the cell is open.
                    assert!(f.nu[c].is_finite());
                }
            }
        }
    }
    assert!(outside > 10, "{outside}");
    assert!(sparse > 10, "{sparse}");
    // The open area adds up to the box.
    let open: f64 = f.open_area.iter().sum::<f64>() * f.cell * f.cell;
    assert!((open - geom.area()).abs() < 1e-6 * geom.area());
    // Left/right mirror symmetry of the grid.
    for iy in 0..f.ny {
        for ix in 0..f.nx {
            let (a, b) = (f.index(ix, iy), f.index(f.nx - 1 - ix, iy));
            assert!((f.open_area[a] - f.open_area[b]).abs() < 1e-9);
        }
    }
}

#[test]
fn window_generation_gaps_and_subsets() {
    let mut sim = equilibrium(9, 2.0);
    let config = FieldConfig {
        averaging: Averaging::Window { seconds: 2.0 },
        cell: 25.0,
        ..FieldConfig::default()
    };
    let mut window = FieldSampler::new(&sim, config);
    let mut cumulative = FieldSampler::new(
        &sim,
        FieldConfig {
            want: FieldSet {
                density: true,
                velocity: false,
                temperature: false,
            },
            averaging: Averaging::Cumulative,
            ..config
        },
    );
    assert_eq!(window.config().cell, 25.0);
    for _ in 0..5 {
        run(&mut sim, &mut window, 1.3);
    }
    let span = window.fields().span;
    assert!((1.89..=2.001).contains(&span), "window span {span}");

    // Only the density: no velocity sums, T and u NaN, ν measured.
    run(&mut sim, &mut cumulative, 3.0);
    let f = cumulative.fields();
    assert!(f.px.is_empty() && f.batch_py.is_empty());
    assert!(f.temperature.iter().all(|t| t.is_nan()));
    assert!(f.nu.iter().any(|v| v.is_finite() && *v > 0.0));
    assert!((f.span - 3.0).abs() < 0.02, "span {}", f.span);
    let conv = convection(&f, sim.geometry());
    assert_eq!(conv.cells, 0);

    // A gap without the sampler is skipped, not counted.
    sim.advance(5.0);
    run(&mut sim, &mut cumulative, 1.0);
    let span = cumulative.fields().span;
    assert!((span - 4.0).abs() < 0.03, "span after a gap {span}");

    // A parameter change restarts the averages (and the grid follows the box).
    sim.set(ParamKey::Lx, 150.0).expect("set lx");
    run(&mut sim, &mut cumulative, 0.5);
    let f = cumulative.fields();
    assert!(f.span <= 0.5 + 1e-9, "span after a change {}", f.span);
    let open: f64 = f.open_area.iter().sum::<f64>() * f.cell * f.cell;
    assert!((open - sim.geometry().area()).abs() < 1e-6 * open);

    // reset() starts again.
    cumulative.reset();
    assert_eq!(cumulative.fields().span, 0.0);
    run(&mut sim, &mut cumulative, 0.2);
    assert!((cumulative.fields().span - 0.2).abs() < 0.011);
}

/// The map error of `grainbox bench accuracy` (grainbox-measure's `compare`): 0 against
/// itself; against an independent run it is positive and about √2 × the reference's own
/// noise when both runs are equally long: measured 1.34–1.61 for ν and 1.37–1.73 for T
/// over eight pairs of seeds (1.43 and 1.65 for this one).
#[test]
fn map_error_is_zero_for_itself_and_noise_for_a_twin() {
    use grainbox_measure::compare::{map_error, reference_noise};
    let average = |seed: u64| {
        let mut sim = equilibrium(seed, 10.0);
        let mut s = FieldSampler::new(
            &sim,
            FieldConfig {
                cell: 20.0,
                ..FieldConfig::default()
            },
        );
        run(&mut sim, &mut s, 20.0);
        s.fields()
    };
    let (a, b) = (average(21), average(22));
    let same = map_error(&a, &a);
    assert_eq!(same.combined(), 0.0);
    assert!((same.coverage - 1.0).abs() < 1e-12);
    let twin = map_error(&b, &a);
    let floor = reference_noise(&a);
    for (e, n, what) in [
        (twin.density, floor.density, "density"),
        (twin.temperature, floor.temperature, "temperature"),
    ] {
        let ratio = e / n;
        assert!(
            (1.25..1.85).contains(&ratio),
            "{what}: error {e}, reference noise {n}, ratio {ratio}"
        );
    }
}

/// The stated errors are honest in a driven, convecting gas too (where no exact answer
/// exists): over 8 independent seeds of `experiment`, each cell's jackknife error (rms over
/// the seeds) matches the spread of its 8 values, as a median over the cells where every
/// seed's cell is valid. (The measurement with 12 seeds: `docs/benchmarks.md`, "Jackknife
/// errors against the spread across seeds".)
#[test]
fn errors_match_the_spread_across_seeds_in_a_convecting_gas() {
    const SEEDS: u64 = 8;
    let runs: Vec<Fields> = std::thread::scope(|s| {
        let handles: Vec<_> = (1..=SEEDS)
            .map(|seed| {
                s.spawn(move || {
                    let p = scenes::find("experiment").expect("scene").params;
                    let mut sim = Simulation::new(p, seed).expect("sim");
                    sim.advance(15.0);
                    let mut sampler = FieldSampler::new(&sim, FieldConfig::default());
                    run(&mut sim, &mut sampler, 10.0);
                    sampler.fields()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("run"))
            .collect()
    });
    let cells = runs[0].nx * runs[0].ny;
    let ratio = |value: fn(&Fields) -> &Vec<f64>, se: fn(&Fields) -> &Vec<f64>| {
        let mut r: Vec<f64> = (0..cells)
            .filter(|&c| runs.iter().all(|f| f.valid[c] && value(f)[c] > 0.0))
            .map(|c| {
                let n = runs.len() as f64;
                let mean = runs.iter().map(|f| value(f)[c]).sum::<f64>() / n;
                let var = runs
                    .iter()
                    .map(|f| (value(f)[c] - mean).powi(2))
                    .sum::<f64>()
                    / (n - 1.0);
                let jk = (runs.iter().map(|f| se(f)[c].powi(2)).sum::<f64>() / n).sqrt();
                jk / var.sqrt()
            })
            .collect();
        assert!(r.len() > 100, "only {} cells", r.len());
        r.sort_by(f64::total_cmp);
        r[r.len() / 2]
    };
    let nu = ratio(|f| &f.nu, |f| &f.stderr_nu);
    let t = ratio(|f| &f.temperature, |f| &f.stderr_t);
    assert!((0.75..1.3).contains(&nu), "jackknife / spread for ν: {nu}");
    assert!((0.75..1.3).contains(&t), "jackknife / spread for T: {t}");
}

/// Field sampling is not part of the event stream: a run with a field sampler has the
/// same events and the same trajectory, bit for bit, as one without.
#[test]
fn field_sampling_leaves_the_events_unchanged() {
    let mut a =
        Simulation::new(scenes::find("equilibrium").expect("scene").params, 12).expect("valid");
    let mut b = a.clone();
    a.run(1.0, u64::MAX, &mut NoSampler);
    let mut fields = FieldSampler::new(&b, FieldConfig::default());
    b.run(1.0, u64::MAX, &mut fields);
    assert_eq!(a.counters(), b.counters());
    assert_eq!(a.state_hash(), b.state_hash());
    assert!(fields.span() > 0.9, "sampled {} s", fields.span());
}
