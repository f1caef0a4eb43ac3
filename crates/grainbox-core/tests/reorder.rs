//! Re-ordering the disks in memory by cell is a relabelling: a gas evolves exactly as
//! without it, and a pile whose touching disks meet at the same instant (taken in list
//! order, which the relabelling changes) stays consistent and comes to rest as before.

use grainbox_core::scenes::{dense_elastic, find};
use grainbox_core::{BaseModel, Gravity, SimParams, Simulation};

/// Every disk's state now (flown to the current time), as bits, sorted: the gas without
/// its labels.
fn unlabelled(sim: &Simulation) -> Vec<[u64; 4]> {
    let mut v = Vec::with_capacity(sim.len());
    sim.for_each_disk(|x, y, vx, vy| v.push([x, y, vx, vy].map(f64::to_bits)));
    v.sort_unstable();
    v
}

fn check(name: &str, params: SimParams, events: u64) -> Simulation {
    let mut plain = Simulation::new(params, 7).expect("valid");
    let mut sorted = plain.clone();
    let mut resting_seen = 0;
    for round in 0..20 {
        plain.run_events(events);
        sorted.run_events(events);
        resting_seen = resting_seen.max(sorted.resting());
        sorted.reorder_by_cell();
        let v = sorted.validate();
        assert!(v.is_clean(), "{name}, round {round}: {v:?}");
        if name == "pile" {
            continue;
        }
        assert_eq!(plain.time(), sorted.time(), "{name}, round {round}");
        assert_eq!(plain.counters(), sorted.counters(), "{name}, round {round}");
        assert!(
            unlabelled(&plain) == unlabelled(&sorted),
            "{name}, round {round}: the gases differ"
        );
    }
    // The relabelling did something: disks in one cell are now neighbours in memory.
    let grid = sorted.grid();
    let cells: Vec<usize> = (0..sorted.len())
        .map(|i| {
            let (x, y, _, _) = sorted.disk(i);
            let (cx, cy) = grid.locate(x, y);
            grid.index(cx, cy)
        })
        .collect();
    let in_order = cells.windows(2).filter(|w| w[0] <= w[1]).count();
    assert!(
        in_order * 10 >= 9 * (cells.len() - 1),
        "{name}: {in_order} of {} in cell order",
        cells.len() - 1
    );
    if name == "pile" {
        assert!(
            resting_seen > 100,
            "{resting_seen} disks at rest in the pile"
        );
    }
    sorted
}

#[test]
fn reordering_by_cell_leaves_the_trajectory_unchanged() {
    check("dense", dense_elastic(2_000, 0.5), 5_000);
    check(
        "experiment",
        find("experiment").expect("scene").params,
        5_000,
    );
    // A piston and drag (the shared decay clock caches by disk).
    check(
        "experiment-rolling",
        find("experiment-rolling").expect("scene").params,
        5_000,
    );
    // Drag and disks coming to rest (their own cell lists).
    let pile = SimParams {
        n: 300,
        lx: 30.0,
        ly: 60.0,
        gravity: Gravity::Fixed(9810.0),
        alpha: 0.2,
        base: BaseModel::Elastic,
        init_t: Some(1e4),
        friction: 5.0,
        ..SimParams::default()
    };
    let mut sim = check("pile", pile, 20_000);
    // It settles as the unsorted pile does (tests/friction.rs: ≥ 290 of 300 by 5 s).
    let end = sim.run(5.0, 2_000_000, &mut grainbox_core::NoSampler);
    assert_eq!(end, grainbox_core::RunEnd::Time, "{} s", sim.time());
    assert!(sim.resting() >= 290, "{} at rest", sim.resting());
}
