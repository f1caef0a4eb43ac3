//! What `grainbox bench accuracy` makes of its runs: every row's split into bias and
//! noise (on its own cells and against the exact fields), the price of each target,
//! and accuracy.csv, accuracy.md, accuracy.png (and the app's price table).

use std::fmt::Write as _;
use std::io::Write as _;

use super::runs::{Done, Maps, cpu_clock};
use super::{AVERAGING, AccuracyArgs, Against, FINE, Group, Kind, Plan, Row, Source, Timed};
use crate::app::accuracy::prices::{
    self, Choice, NoiseLaw, PresetPrice, Prices, TARGETS, TargetPrice, bias_text, pct, seconds,
};
use crate::cli::CliError;
use crate::cli::bench::stats::{finite_upper_median, range};
use crate::cli::plot::{Curve, Panel, error_panels};
use grainbox_measure::bias::{Part, Split, split, split_scalar};

/// The runs' maps and costs, sorted by what they are.
pub struct Measured {
    /// The exact reference: [run][sampler].
    reference: Vec<Vec<Maps>>,
    /// The default runs: [run][averaging time][sampler].
    fan: Vec<Vec<Vec<Maps>>>,
    /// The runs of their own: [set][run].
    sets: Vec<Vec<Maps>>,
    /// Cost per simulated second of each row's setting, s.
    row_cost: Vec<f64>,
    /// Cost per simulated second of the bare event loop, of the exact reference and of
    /// the friction reference, s.
    bare: f64,
    reference_cost: f64,
    friction_reference_cost: f64,
    /// When each measuring run counted as relaxed, simulated s.
    settled: Vec<f64>,
    /// Runs whose relaxation criterion gave up.
    gave_up: usize,
}

impl Measured {
    /// Sorts the finished jobs.
    pub fn collect(plan: &Plan, results: Vec<(Kind, Done)>) -> Self {
        let mut m = Measured {
            reference: Vec::new(),
            fan: Vec::new(),
            sets: vec![Vec::new(); plan.sets.len()],
            row_cost: vec![f64::NAN; plan.rows.len()],
            bare: f64::NAN,
            reference_cost: f64::NAN,
            friction_reference_cost: f64::NAN,
            settled: Vec::new(),
            gave_up: 0,
        };
        let mut timings = Vec::new();
        // Jobs finish in any order: sort each kind by seed, so the tables do not depend
        // on the scheduling.
        let mut results = results;
        results.sort_by_key(|(_, d)| d.job.seed);
        for (kind, d) in results {
            let per_s = d.cost / d.job.time;
            if !matches!(kind, Kind::Timing(_)) {
                m.settled.push(d.settled);
                m.gave_up += usize::from(d.gave_up);
            }
            match kind {
                Kind::Reference => m.reference.push(d.maps),
                Kind::Fan => {
                    let mut times = d.snapshots;
                    times.push(d.maps);
                    m.fan.push(times);
                }
                Kind::Set(k) => {
                    if let Some(maps) = d.maps.into_iter().next() {
                        m.sets[k].push(maps);
                    }
                }
                Kind::Timing(Timed::Row(_)) => timings.push((d.job.params, d.job.fields[0], per_s)),
                Kind::Timing(Timed::Bare) => m.bare = per_s,
                Kind::Timing(Timed::Reference) => m.reference_cost = per_s,
                Kind::Timing(Timed::FrictionReference) => m.friction_reference_cost = per_s,
            }
        }
        for (r, cost) in plan.rows.iter().zip(&mut m.row_cost) {
            if let Some(t) = timings.iter().find(|t| t.0 == r.params && t.1 == r.field) {
                *cost = t.2;
            }
        }
        m
    }
}

/// One row, measured.
pub struct Analysed<'a> {
    /// The setting.
    pub row: &'a Row,
    /// Cost per simulated second, s.
    pub cost: f64,
    /// Cost of one run's averaging, s.
    pub wall: f64,
    /// Against the reference on the row's own cells.
    pub own: Split,
    /// Against the finest reference (exact fields), where there is one.
    pub fine: Option<Split>,
    /// Convection intensity: (bias, its error, noise of one run), relative.
    pub intensity: (f64, f64, f64),
}

impl Analysed<'_> {
    /// How `part`'s noise falls with the wall time of averaging, from this row's.
    fn noise(&self, part: &Part, exponent: f64) -> NoiseLaw {
        NoiseLaw {
            noise2: part.noise2,
            at: self.wall,
            exponent,
        }
    }
}

fn maps_of<'m>(m: &'m Measured, plan: &Plan, source: Source) -> Vec<&'m Maps> {
    match source {
        Source::Fan { sampler, time } => {
            let k = plan
                .fan_times
                .iter()
                .position(|&t| (t - time).abs() < 1e-9)
                .unwrap_or(0);
            m.fan
                .iter()
                .filter_map(|run| run.get(k)?.get(sampler))
                .collect()
        }
        Source::Own { set } => m.sets[set].iter().collect(),
    }
}

fn fields(maps: &[&Maps]) -> Vec<grainbox_measure::fields::Fields> {
    maps.iter().map(|m| m.fields.clone()).collect()
}

/// Every row's split.
pub fn analyse<'a>(plan: &'a Plan, m: &Measured, scale: f64) -> Vec<Analysed<'a>> {
    let reference_on = |cell: f64| -> Vec<&Maps> {
        let k = plan.reference[1..]
            .iter()
            .position(|c| c.cell == cell)
            .map_or(0, |k| k + 1);
        m.reference.iter().filter_map(|run| run.get(k)).collect()
    };
    let fine: Vec<&Maps> = m.reference.iter().filter_map(|run| run.first()).collect();
    let default_source = Source::Fan {
        sampler: 0,
        time: AVERAGING * scale,
    };
    plan.rows
        .iter()
        .zip(&m.row_cost)
        .map(|(row, &cost)| {
            let runs = maps_of(m, plan, row.source);
            let refs: Vec<&Maps> = match row.against {
                Against::Exact => reference_on(row.field.cell),
                Against::Friction => m.sets[0].iter().collect(),
                Against::Default => maps_of(m, plan, default_source),
            };
            let run_fields = fields(&runs);
            let own = split(&run_fields, &fields(&refs));
            let fine = (row.against == Against::Exact).then(|| split(&run_fields, &fields(&fine)));
            let intensity = split_scalar(
                &runs.iter().map(|x| x.intensity).collect::<Vec<_>>(),
                &refs.iter().map(|x| x.intensity).collect::<Vec<_>>(),
            );
            Analysed {
                row,
                cost,
                wall: cost * row.time,
                own,
                fine,
                intensity,
            }
        })
        .collect()
}

/// The cheapest of `candidates` to reach each target with the part `part` picks.
fn cheapest(
    candidates: &[&Analysed<'_>],
    part: &dyn Fn(&Analysed<'_>) -> Option<Part>,
    target: f64,
    exponent: f64,
) -> Choice {
    let mut best: Option<Choice> = None;
    let mut floor: Option<Choice> = None;
    for a in candidates {
        let Some(p) = part(a) else { continue };
        let wall = a.noise(&p, exponent).time_to(target, p.bias2.max(0.0));
        let c = Choice {
            knob: a.row.knob,
            value: a.row.number,
            wall,
            time: wall / a.cost,
            floor: p.bias(),
        };
        if wall.is_finite() && best.is_none_or(|b| wall < b.wall) {
            best = Some(c);
        }
        if c.floor.is_finite() && floor.is_none_or(|f| c.floor < f.floor) {
            floor = Some(Choice {
                wall: f64::INFINITY,
                time: f64::INFINITY,
                ..c
            });
        }
    }
    best.or(floor).unwrap_or(Choice {
        knob: "none",
        value: f64::NAN,
        wall: f64::INFINITY,
        time: f64::INFINITY,
        floor: f64::NAN,
    })
}

/// β of noise ∝ t^−β: the least-squares slope of ln(noise) against ln(t) over the
/// averaging-time rows (own cells), or 1/2 without two of them.
pub fn noise_exponent(rows: &[Analysed<'_>]) -> f64 {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter(|a| a.row.knob == "averaging_time_s")
        .map(|a| (a.row.time.ln(), a.own.combined.noise().ln()))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    if points.len() < 2 {
        return 0.5;
    }
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let beta = -sxy / sxx;
    if beta.is_finite() && beta > 0.05 {
        beta
    } else {
        0.5
    }
}

/// The price table and the presets' prices.
pub fn prices(rows: &[Analysed<'_>]) -> Prices {
    let exponent = noise_exponent(rows);
    let priced: Vec<&Analysed<'_>> = rows
        .iter()
        .filter(|a| {
            a.row.group == Group::Knob
                && a.row.against == Against::Exact
                && a.row.knob != "averaging_time_s"
        })
        .collect();
    let on_cells: Vec<&Analysed<'_>> = priced
        .iter()
        .copied()
        .filter(|a| a.row.field.cell == grainbox_measure::fields::DEFAULT_CELL)
        .collect();
    let targets = TARGETS.map(|target| TargetPrice {
        target,
        cells: cheapest(&on_cells, &|a| Some(a.own.combined), target, exponent),
        fields: cheapest(&priced, &|a| a.fine.map(|f| f.combined), target, exponent),
    });
    let presets = crate::app::accuracy::Preset::ALL.map(|p| {
        let a = rows
            .iter()
            .find(|a| a.row.group == Group::Preset && a.row.value == p.name());
        match a {
            Some(a) => PresetPrice {
                preset: p.name(),
                window: p.knobs().window,
                cell: a.row.field.cell,
                dt: a.row.field.dt,
                bias: a.own.combined.bias(),
                bias_err: a.own.combined.bias_err(),
                resolution: a.fine.map_or(f64::NAN, |f| f.combined.bias()),
                noise_t: a.own.combined.noise2 * a.row.time,
                time: a.row.time,
                exponent,
                cost: a.cost,
            },
            None => PresetPrice {
                preset: p.name(),
                window: p.knobs().window,
                cell: f64::NAN,
                dt: f64::NAN,
                bias: f64::NAN,
                bias_err: f64::NAN,
                resolution: f64::NAN,
                noise_t: f64::NAN,
                time: f64::NAN,
                exponent,
                cost: f64::NAN,
            },
        }
    });
    Prices { presets, targets }
}

/// The CSV header of accuracy.csv.
pub const HEADER: &str = "knob,value,wall_time_s,error,bias,bias_err,noise,noise_err,\
error_density,error_temperature,error_velocity,bias_density,bias_temperature,bias_velocity,\
fine_error,fine_bias,fine_bias_err,intensity_bias,intensity_bias_err,coverage,sim_time_s,\
seeds,group,reference";

fn write_csv(path: &std::path::Path, rows: &[Analysed<'_>]) -> Result<(), CliError> {
    let mut csv = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(csv, "{HEADER}")?;
    let g = |x: f64| format!("{x:.5}");
    for a in rows {
        let (o, f) = (&a.own, a.fine.unwrap_or_default());
        let nan = a.fine.is_none();
        let fine = |x: f64| if nan { "NaN".into() } else { g(x) };
        writeln!(
            csv,
            "{},{},{:.4},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.4},{},{},{},{}",
            a.row.knob,
            a.row.value,
            a.wall,
            g(o.combined.error()),
            g(o.combined.bias()),
            g(o.combined.bias_err()),
            g(o.combined.noise()),
            g(o.combined.noise_err()),
            g(o.density.error()),
            g(o.temperature.error()),
            g(o.velocity.error()),
            g(o.density.bias()),
            g(o.temperature.bias()),
            g(o.velocity.bias()),
            fine(f.combined.error()),
            fine(f.combined.bias()),
            fine(f.combined.bias_err()),
            g(a.intensity.0),
            g(a.intensity.1),
            o.coverage,
            a.row.time,
            o.runs,
            match a.row.group {
                Group::Knob => "knob",
                Group::Preset => "preset",
                Group::Model => "model",
            },
            a.row.against.name()
        )?;
    }
    csv.flush()?;
    Ok(())
}

fn bias_of(p: &Part) -> String {
    bias_text(p.bias(), p.bias_err())
}

/// The signed intensity bias with its error.
fn intensity_text(i: (f64, f64, f64)) -> String {
    if !i.0.is_finite() {
        return "–".into();
    }
    format!("{:+.1} ± {:.1} %", 100.0 * i.0, 100.0 * i.1)
}

fn table(rows: &[&Analysed<'_>], fine: bool) -> String {
    let mut s = String::new();
    s.push_str("| knob | value | wall s | error | bias | noise | bias ν | bias T | bias u |");
    if fine {
        s.push_str(" exact fields: error | bias |");
    }
    s.push_str(" intensity bias |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    if fine {
        s.push_str(" --- | --- |");
    }
    s.push_str(" --- |\n");
    for a in rows {
        let o = &a.own;
        let value = if a.row.default {
            format!("**{}**", a.row.value)
        } else {
            a.row.value.clone()
        };
        let _ = write!(
            s,
            "| {} | {value} | {:.2} | {} | {} | {} | {} | {} | {} |",
            a.row.knob,
            a.wall,
            pct(o.combined.error()),
            bias_of(&o.combined),
            pct(o.combined.noise()),
            bias_of(&o.density),
            bias_of(&o.temperature),
            bias_of(&o.velocity),
        );
        if fine {
            match &a.fine {
                Some(f) => {
                    let _ = write!(
                        s,
                        " {} | {} |",
                        pct(f.combined.error()),
                        bias_of(&f.combined)
                    );
                }
                None => s.push_str(" – | – |"),
            }
        }
        let _ = writeln!(s, " {} |", intensity_text(a.intensity));
    }
    s
}

fn markdown(
    args: &AccuracyArgs,
    scale: f64,
    rows: &[Analysed<'_>],
    m: &Measured,
    p: &Prices,
    total: f64,
) -> String {
    let mut s = String::new();
    let sets: Vec<String> = args.sets.iter().map(ToString::to_string).collect();
    let clock = if cpu_clock() {
        "the CPU time of the run's thread (its wall time on an idle core)"
    } else {
        "wall time (this system does not report a thread's CPU time)"
    };
    let _ = writeln!(
        s,
        "Scene `{}`{}, {} seeds per setting (from {}), {} reference runs, averaging times × \
         {scale}; {total:.0} s in all. Wall s: {clock}. Error, bias and noise: the RMS of the \
         relative L2 norms of ν, T and u, for one run of the row's averaging time (see \
         docs/accuracy-and-effects.md). A bias is \"x ± σ\" when resolved (bias² above twice its error), else \
         \"< bound\" (one sigma). Bold: the default setting.\n",
        args.scene.name,
        if sets.is_empty() {
            String::new()
        } else {
            format!(" ({})", sets.join(", "))
        },
        args.seeds,
        args.seed,
        args.references
    );
    let knobs: Vec<&Analysed<'_>> = rows.iter().filter(|a| a.row.group == Group::Knob).collect();
    let (exact, friction): (Vec<&Analysed<'_>>, Vec<&Analysed<'_>>) =
        knobs.iter().partition(|a| a.row.against == Against::Exact);
    s.push_str("Against the exact model, on the row's own cells and against the exact fields (2.5 mm):\n\n");
    s.push_str(&table(&exact, true));
    let _ = writeln!(
        s,
        "\nFriction's step (γ = {} 1/s), against its reference at a {} ms step, on 10 mm cells:\n",
        super::FRICTION,
        1e3 * super::FRICTION_REFERENCE_DT
    );
    s.push_str(&table(&friction, false));
    let presets: Vec<&Analysed<'_>> = rows
        .iter()
        .filter(|a| a.row.group == Group::Preset)
        .collect();
    s.push_str(
        "\nThe app's presets (their cells and sampling interval, cumulative averaging):\n\n",
    );
    s.push_str(&table(&presets, true));
    let models: Vec<&Analysed<'_>> = rows
        .iter()
        .filter(|a| a.row.group == Group::Model)
        .collect();
    s.push_str(
        "\nModel comparison, not an accuracy knob: the bias is the difference from the \
         default model's runs (thermal wall), both with the default knobs:\n\n",
    );
    s.push_str(&table(&models, false));
    s.push_str("\n**Price of a target error** (wall time of the averaging, from each setting's noise per wall second and its bias; the cheapest of the knob rows):\n\n");
    s.push_str(&prices::markdown(p));
    // The references against the rows.
    let default = rows.iter().find(|a| a.row.default);
    // (noise of the friction references' mean, of a friction row's runs' mean)
    let friction = rows
        .iter()
        .find(|a| a.row.against == Against::Friction)
        .map_or((f64::NAN, f64::NAN), |a| {
            let o = &a.own;
            (
                o.reference_noise2.sqrt(),
                (o.combined.noise2 / o.runs as f64).sqrt(),
            )
        });
    if let Some(d) = default {
        let o = &d.own;
        let ref_noise = o.reference_noise2.sqrt();
        let row_mean = (o.combined.noise2 / o.runs as f64).sqrt();
        let _ = writeln!(
            s,
            "\n**References.** The exact model (tc = v_el = 0), {} runs of {:.0} s each, fields \
             every {} ms on {} mm cells and every {} ms on each row's cells: {} s per simulated \
             second (the bare event loop: {}). On 10 mm cells the mean of the reference runs \
             has a noise of {}: {:.1}× below one default run ({}) and {:.1}× below the mean of \
             the default row's {} runs ({}), so the bias's error is mostly the rows' own. The \
             friction reference: {} runs of {:.0} s, {} s per simulated second; its mean's noise \
             {}, {:.1}× below the mean of a friction row's runs ({}).",
            m.reference.len(),
            super::REFERENCE * scale,
            1e3 * FINE.1,
            FINE.0,
            1e3 * super::REFERENCE_DT,
            format_cost(m.reference_cost),
            format_cost(m.bare),
            pct(ref_noise),
            o.combined.noise() / ref_noise,
            pct(o.combined.noise()),
            row_mean / ref_noise,
            o.runs,
            pct(row_mean),
            m.sets[0].len(),
            super::FRICTION_REFERENCE_TIME * scale,
            format_cost(m.friction_reference_cost),
            pct(friction.0),
            friction.1 / friction.0,
            pct(friction.1),
        );
    }
    let _ = writeln!(
        s,
        "\n**Warm-up.** Every run averages from the moment the relaxation criterion says the \
         gas has settled (median {:.1} s after the start, {} to {}; {} gave up).",
        finite_upper_median(&m.settled),
        seconds(range(&m.settled).0),
        seconds(range(&m.settled).1),
        m.gave_up
    );
    s
}

fn format_cost(c: f64) -> String {
    if c.is_finite() {
        format!("{c:.4}")
    } else {
        "–".into()
    }
}

/// The curves of accuracy.png: error against wall time, the bias floor, measured points.
fn curves(rows: &[Analysed<'_>], fine: bool) -> Vec<Curve> {
    let exponent = noise_exponent(rows);
    let pick = |a: &Analysed<'_>| -> Option<Part> {
        if fine {
            a.fine.map(|f| f.combined)
        } else {
            Some(a.own.combined)
        }
    };
    let wanted: &[(&str, &str)] = if fine {
        &[
            ("grid_mm", "5"),
            ("grid_mm", "10"),
            ("grid_mm", "20"),
            ("grid_mm", "40"),
            ("tc_s", "0.001"),
        ]
    } else {
        &[
            ("grid_mm", "10"),
            ("sample_dt_s", "0.1"),
            ("tc_s", "0.001"),
            ("v_el_mm_s", "50"),
            ("grid_mm", "40"),
        ]
    };
    let mut out = Vec::new();
    for &(knob, value) in wanted {
        let Some(a) = rows
            .iter()
            .find(|a| a.row.knob == knob && a.row.value == value)
        else {
            continue;
        };
        let Some(p) = pick(a) else { continue };
        let mut points = vec![(a.wall, p.error(), error_err(&p))];
        if a.row.default {
            // The averaging-time rows: the same setting, other times.
            for b in rows.iter().filter(|b| b.row.knob == "averaging_time_s") {
                if let Some(q) = pick(b) {
                    points.push((b.wall, q.error(), error_err(&q)));
                }
            }
        }
        let label = if a.row.default {
            "default (10 mm, 10 ms; averaging times)".to_owned()
        } else {
            format!("{} = {}", a.row.knob, a.row.value)
        };
        out.push(Curve {
            label,
            floor: p.bias2.max(0.0).sqrt(),
            floor_resolved: p.resolved(2.0),
            noise: a.noise(&p, exponent),
            points,
        });
    }
    out
}

/// Standard error of a part's error, from those of bias² and noise².
fn error_err(p: &Part) -> f64 {
    let e = p.error();
    if e > 0.0 {
        (p.bias2_err.powi(2) + p.noise2_err.powi(2)).sqrt() / (2.0 * e)
    } else {
        f64::NAN
    }
}

/// Writes accuracy.csv, accuracy.md, accuracy.png (and the price table if asked).
pub fn write(
    args: &AccuracyArgs,
    scale: f64,
    plan: &Plan,
    m: &Measured,
    total: f64,
) -> Result<(), CliError> {
    let rows = analyse(plan, m, scale);
    // Rounded as prices_table.rs holds them: the report and the app quote the same.
    let p = prices::rounded(&prices(&rows));
    write_csv(&args.out.join("accuracy.csv"), &rows)?;
    let x_label = if cpu_clock() {
        "wall time of the averaging (CPU s of one core)"
    } else {
        "wall time of the averaging (s)"
    };
    let own = curves(&rows, false);
    let fine = curves(&rows, true);
    error_panels(
        &args.out.join("accuracy.png"),
        &[
            Panel {
                title: "On the maps' own cells",
                x_label,
                y_label: "error of one run (RMS of ν, T, u)",
                curves: &own,
            },
            Panel {
                title: "Against the exact fields (2.5 mm)",
                x_label,
                y_label: "error of one run (RMS of ν, T, u)",
                curves: &fine,
            },
        ],
    )?;
    let md = markdown(args, scale, &rows, m, &p, total);
    std::fs::write(args.out.join("accuracy.md"), &md)?;
    let measured = format!(
        "grainbox bench accuracy on the {} scene: {} seeds per setting, averaging times × {scale}, \
         {} (2 shared cores)",
        args.scene.name,
        args.seeds,
        if cpu_clock() { "CPU time" } else { "wall time" }
    );
    let table = prices::render(&measured, &p);
    std::fs::write(args.out.join("prices_table.rs"), &table)?;
    if let Some(path) = &args.prices {
        std::fs::write(path, &table)
            .map_err(|e| CliError::Io(format!("cannot write {}: {e}", path.display())))?;
    }
    print!("{md}");
    eprintln!(
        "grainbox: bench accuracy took {total:.0} s; wrote accuracy.csv, accuracy.png, \
         accuracy.md, prices_table.rs in {}",
        args.out.display()
    );
    Ok(())
}
