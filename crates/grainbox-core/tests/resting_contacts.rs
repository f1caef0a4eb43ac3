//! Resting contacts never change the physics: a disk rests only where its supports hold
//! it, an elastic system keeps its energy with resting on, a row of disks at rest passes a
//! push on, the piston's release never loops, and a stall is seen however the run is cut.
//! Each test here failed on the rules before these (named in its doc comment).

mod common;

use grainbox_core::{
    BaseModel, Gravity, NoSampler, ParamKey, RunEnd, Sampler, SimParams, Simulation,
};

/// Everything elastic on an elastic floor, under gravity `g`, with the default guards.
fn elastic_floor(g: f64, lx: f64) -> SimParams {
    SimParams {
        lx,
        ly: 60.0,
        gravity: Gravity::Fixed(g),
        alpha: 1.0,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        ..SimParams::default()
    }
}

/// Kinetic plus potential energy, mm²/s².
fn energy(sim: &Simulation) -> f64 {
    sim.kinetic_energy() + sim.potential_energy()
}

/// A disk sliding on a flat elastic floor, everything elastic, keeps sliding with its
/// energy: the floor alone holds nothing sideways. Before, the hop guard's hop of exactly
/// tc made `now − last < tc` a rounding tie that switched on the trap speed: at
/// g = 9810 mm/s² a 30 mm/s slider stopped after 197 events, losing all its kinetic
/// energy; at g = 350 an 8 mm/s one.
#[test]
fn a_disk_sliding_on_an_elastic_floor_keeps_its_energy() {
    for (g, speed) in [(9810.0, 30.0), (9810.0, 50.0), (350.0, 8.0)] {
        let mut sim =
            Simulation::from_disks(elastic_floor(g, 200.0), 1, &[(10.0, 0.5, speed, 0.0)])
                .expect("valid");
        let e0 = energy(&sim);
        sim.run(2.0, 2_000_000, &mut NoSampler);
        let (_, _, vx, _) = sim.disk(0);
        let e1 = energy(&sim);
        assert!(
            (e1 - e0).abs() <= 1e-9 * e0,
            "g = {g}, {speed} mm/s: energy {e0} → {e1} after {:?}",
            sim.counters()
        );
        assert!(
            vx.abs() > 0.99 * speed,
            "g = {g}: slides at {vx} mm/s, not {speed}"
        );
        assert_eq!(sim.resting(), 0, "g = {g}: a slider came to rest");
    }
}

/// All elastic: disk A slides at 30 mm/s into disk B at rest on the floor. B leaves at
/// 30 mm/s and A stops: the collision of equal masses. Before, the second `land()` after
/// B came to rest ran after `kick()` had set A's collision time to now, so A's contact
/// always counted as lasting and A froze below the trap speed with B: both at rest,
/// energy 10260 → 9810.
#[test]
fn a_disk_hitting_one_at_rest_sets_it_moving() {
    let p = elastic_floor(9810.0, 200.0);
    let mut sim = Simulation::from_disks(p, 1, &[(90.0, 0.5, 30.0, 0.0), (100.0, 0.5, 0.0, 0.0)])
        .expect("valid");
    let e0 = energy(&sim);
    sim.run(1.0, 2_000_000, &mut NoSampler);
    let (xa, _, va, _) = sim.disk(0);
    let (xb, _, vb, _) = sim.disk(1);
    assert!((vb - 30.0).abs() < 1e-3, "B at {vb} mm/s (x = {xb})");
    assert!(va.abs() < 1e-3, "A at {va} mm/s (x = {xa})");
    assert!(
        (energy(&sim) - e0).abs() <= 1e-9 * e0,
        "energy {e0} → {}",
        energy(&sim)
    );
}

/// Newton's cradle: four disks at rest in a row on a frictionless floor, hit end-on at
/// 100 mm/s. The push passes along the row: the last disk leaves at 100 mm/s, the others
/// stay, and the momentum along the floor is conserved. Before, a row of disks at rest
/// was rigid (`blocked` counted every disk at rest as fixed): the flier bounced back and
/// the row never moved, 200 mm/s of momentum gone into the floor.
#[test]
fn a_row_at_rest_hit_end_on_is_newtons_cradle() {
    // Elastic disks; the walls, far away, dissipate (so disks may come to rest at all).
    let p = SimParams {
        alpha_w: 0.7,
        ..elastic_floor(9810.0, 200.0)
    };
    let row = [
        (80.0, 0.5, 100.0, 0.0),
        (100.0, 0.5, 0.0, 0.0),
        (101.0, 0.5, 0.0, 0.0),
        (102.0, 0.5, 0.0, 0.0),
        (103.0, 0.5, 0.0, 0.0),
    ];
    let mut sim = Simulation::from_disks(p, 1, &row).expect("valid");
    // The row comes to rest before the flier arrives (0.2 s later).
    sim.advance(0.1);
    assert!(sim.resting() >= 4, "{} at rest", sim.resting());
    sim.advance(0.4);
    let px: f64 = (0..5).map(|i| sim.disk(i).2).sum();
    assert!(
        (px - 100.0).abs() < 1e-6,
        "momentum along the floor 100 → {px} mm/s"
    );
    let (_, _, last, _) = sim.disk(4);
    assert!(
        (last - 100.0).abs() < 1e-3,
        "the last disk leaves at {last} mm/s"
    );
    for i in 0..4 {
        let (_, _, vx, _) = sim.disk(i);
        assert!(vx.abs() < 1e-3, "disk {i} moves at {vx} mm/s");
    }
}

/// The same cradle with everything elastic: the energy is conserved to 1e-9 too (the
/// disks at rest are exactly at rest, so resting costs nothing).
#[test]
fn an_elastic_cradle_keeps_its_energy() {
    let row = [
        (80.0, 0.5, 100.0, 0.0),
        (100.0, 0.5, 0.0, 0.0),
        (101.0, 0.5, 0.0, 0.0),
        (102.0, 0.5, 0.0, 0.0),
    ];
    let mut sim = Simulation::from_disks(elastic_floor(9810.0, 200.0), 1, &row).expect("valid");
    let e0 = energy(&sim);
    sim.advance(0.5);
    assert!(
        (energy(&sim) - e0).abs() <= 1e-9 * e0,
        "energy {e0} → {}",
        energy(&sim)
    );
    let (_, _, last, _) = sim.disk(3);
    assert!(
        (last - 100.0).abs() < 1e-3,
        "the last disk leaves at {last} mm/s"
    );
}

/// A dense cold layer (four rows, hexagonal, small random velocities) on an elastic floor,
/// everything elastic, resting on: kinetic plus potential energy is conserved to 1e-9
/// over 2e5 events, at g = 350 and g = 9810. Before, lasting contacts in the layer were
/// frozen at the trap speed and disks confined plastically against the floor.
#[test]
fn a_dense_cold_elastic_layer_keeps_its_energy() {
    for (g, v) in [(350.0, 3.0), (9810.0, 10.0)] {
        let mut disks = Vec::new();
        let mut seed = 12345u64;
        let mut random = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for row in 0..4 {
            for k in 0..38 {
                let x = 0.6 + k as f64 * 1.001 + if row % 2 == 1 { 0.5 } else { 0.0 };
                let y = 0.5 + row as f64 * 0.8665;
                disks.push((x, y, v * random(), v * random()));
            }
        }
        let mut sim = Simulation::from_disks(elastic_floor(g, 40.0), 3, &disks).expect("valid");
        let e0 = energy(&sim);
        let end = sim.run(f64::INFINITY, 200_000, &mut NoSampler);
        assert_eq!(end, RunEnd::Events, "g = {g}: {:?}", sim.stall());
        let e1 = energy(&sim);
        assert!(
            (e1 - e0).abs() <= 1e-9 * e0,
            "g = {g}: energy {e0} → {e1} (relative {:.2e}) at t = {}",
            (e1 - e0) / e0,
            sim.time()
        );
        assert!(sim.validate().is_clean(), "g = {g}: {:?}", sim.validate());
    }
}

/// The piston's release: one disk riding a 15 Hz, 1.3 mm piston (Γ ≈ 1.2) under
/// g = 9810. Before, the release came at y_p″ = −g exactly, where the push was known only
/// to its round-off: the search found a contact at s = 0, the bounce left the relative
/// velocity at 0, and the run stalled at t = 0.21077 s.
#[test]
fn a_disk_on_a_piston_passes_its_release() {
    let p = SimParams {
        n: 1,
        lx: 40.0,
        ly: 80.0,
        gravity: Gravity::Fixed(9810.0),
        base: BaseModel::Piston,
        freq: 15.0,
        amp: 1.3,
        alpha: 0.7,
        alpha_b: 0.5,
        alpha_w: 0.7,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 1).expect("valid");
    let end = sim.run(1.0, 5_000_000, &mut NoSampler);
    assert_eq!(end, RunEnd::Time, "t = {}: {:?}", sim.time(), sim.stall());
}

/// `n` disks in a box `lx` mm wide on a piston of `freq` Hz with Γ = `gamma` under
/// g = 9810 mm/s² (all restitutions 0.5), dropped from a granular temperature of 100.
fn pile_on_piston(n: usize, lx: f64, freq: f64, gamma: f64) -> SimParams {
    let g = 9810.0;
    let omega = 2.0 * std::f64::consts::PI * freq;
    let amp = gamma * g / (omega * omega);
    SimParams {
        n,
        lx,
        ly: 60.0 + 4.0 * amp,
        gravity: Gravity::Fixed(g),
        base: BaseModel::Piston,
        freq,
        amp,
        alpha: 0.5,
        alpha_b: 0.5,
        alpha_w: 0.5,
        init_t: Some(100.0),
        ..SimParams::default()
    }
}

/// Disks settling on pistons from Γ = 1.05 to 10 and 1 to 20 Hz: one disk, and a pile
/// of 120 (eight layers) in a box exactly 15 σ wide, whose bottom rows fill it without
/// slack. Every run reaches t = 1 s (before, every Γ between ~1 and ~10 where disks
/// settled on the piston stalled at the first release: 17 of these 46 runs within
/// 0.45 s; and with sequential impulses as the jam answer, rows squeezed between the
/// pile and a wall, and two disks sliding into a slot a hair narrower than 2σ, stalled 4
/// of the 14 piles).
#[test]
fn disks_on_pistons_pass_their_releases() {
    let mut stalls = Vec::new();
    for freq in [1.0, 2.0, 5.0, 10.0, 20.0] {
        for gamma in [1.05, 1.5, 2.0, 3.0, 5.0, 10.0] {
            if pile_on_piston(1, 40.0, freq, gamma).amp > 20.0 {
                continue;
            }
            for (n, lx) in [(1, 40.0), (120, 15.0)] {
                let p = pile_on_piston(n, lx, freq, gamma);
                let mut sim = Simulation::new(p, 2).expect("valid");
                let end = sim.run(1.0, 20_000_000, &mut NoSampler);
                let case = format!("Γ = {gamma}, f = {freq} Hz, n = {n}: t = {}", sim.time());
                match end {
                    RunEnd::Time => {
                        assert!(sim.validate().is_clean(), "{case}: {:?}", sim.validate());
                    }
                    _ => stalls.push(format!("{case}: {end:?} {:?}", sim.stall())),
                }
            }
        }
    }
    assert!(
        stalls.is_empty(),
        "{} runs stalled: {stalls:#?}",
        stalls.len()
    );
}

/// A jam (disks in flight wedged between the pile at rest and each other, exchanging
/// round-off velocities: a creeping clock) in a 120-disk pile on a Γ = 1.5, 10 Hz piston
/// gets a Moreau–Jean step of its contacts (plastic, with a 0.1 ms look-ahead) and the run
/// goes on to t = 1 s (without any answer it stalls at t = 0.57 s).
#[test]
fn a_jam_in_a_pile_on_a_piston_is_answered_plastically() {
    let p = pile_on_piston(120, 15.0, 10.0, 1.5);
    let mut sim = Simulation::new(p, 2).expect("valid");
    let end = sim.run(1.0, 20_000_000, &mut NoSampler);
    assert_eq!(end, RunEnd::Time, "t = {}: {:?}", sim.time(), sim.stall());
    let jams = sim.counters().jams;
    assert!(jams >= 1, "no jam was answered ({:?})", sim.counters());
    assert!(sim.validate().is_clean(), "{:?}", sim.validate());
}

/// A sampler whose samples come ever closer together: a clock that creeps.
struct Creeping {
    next: f64,
}

impl Sampler for Creeping {
    fn next_sample_time(&self) -> f64 {
        self.next
    }
    fn sample(&mut self, _sim: &Simulation) {
        self.next += 1e-13;
    }
}

/// Runs `sim` in up to 100 chunks of 1000 events, as the app's frames do; how the last
/// chunk ended.
fn in_chunks(sim: &mut Simulation, sampler: &mut dyn Sampler) -> RunEnd {
    let mut end = RunEnd::Events;
    for _ in 0..100 {
        end = sim.run(f64::INFINITY, 1000, sampler);
        if end != RunEnd::Events {
            break;
        }
    }
    end
}

/// The 20-disk `experiment` gas the stall tests run.
fn small_gas() -> Simulation {
    Simulation::new(
        SimParams {
            n: 20,
            ..SimParams::default()
        },
        1,
    )
    .expect("valid")
}

/// A clock that creeps (less than 10 µs over 16 events per disk + 10 000) is a stall,
/// even when the run is cut into chunks as the app cuts it. Before, each `run` started a
/// new watch, so chunks below the limit never tripped it (7.9 M events in 5 s of wall
/// time with the clock fixed), and a creeping clock was never one.
#[test]
fn a_creeping_clock_stops_a_chunked_run() {
    let mut sim = small_gas();
    sim.advance(0.1);
    let mut sampler = Creeping { next: sim.time() };
    assert_eq!(in_chunks(&mut sim, &mut sampler), RunEnd::Stalled);
    let stall = sim.stall().expect("a stall");
    assert!(stall.creeping, "{stall}");
    assert!(stall.to_string().contains("crept"), "{stall}");
    assert!(!sim.validate().is_clean());
}

/// A clock that stands still is seen in chunks too.
#[test]
fn a_stalled_clock_stops_a_chunked_run() {
    let mut sim = small_gas();
    struct Stuck;
    impl Sampler for Stuck {
        fn next_sample_time(&self) -> f64 {
            0.05
        }
        fn sample(&mut self, _sim: &Simulation) {}
    }
    assert_eq!(in_chunks(&mut sim, &mut Stuck), RunEnd::Stalled);
    assert!(!sim.stall().expect("a stall").creeping);
}

/// `rest = off`: no disk ever rests; on the `experiment` scene (a thermal base holds no
/// disk) the trajectory is the same bit for bit either way.
#[test]
fn rest_off_rests_nothing_and_leaves_experiment_unchanged() {
    let mut on = Simulation::new(SimParams::default(), 4).expect("valid");
    let mut off = on.clone();
    off.set(ParamKey::Rest, false).expect("valid");
    let mut off_fresh = Simulation::new(
        SimParams {
            rest: false,
            ..SimParams::default()
        },
        4,
    )
    .expect("valid");
    on.advance(5.0);
    off_fresh.advance(5.0);
    assert_eq!(
        on.state_hash(),
        off_fresh.state_hash(),
        "experiment with rest on and off"
    );
    off.advance(0.1);
    let pile = SimParams {
        n: 200,
        lx: 20.0,
        ly: 60.0,
        gravity: Gravity::Fixed(9810.0),
        alpha: 0.3,
        base: BaseModel::Elastic,
        init_t: Some(1e3),
        rest: false,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(pile, 5).expect("valid");
    let mut most = 0;
    for _ in 0..20 {
        sim.run(f64::INFINITY, 20_000, &mut NoSampler);
        most = most.max(sim.resting());
    }
    assert_eq!(most, 0, "a disk came to rest with rest = off");
}

/// Under exact friction a disk riding the piston feels the drag −γ·v_p too, so the piston
/// leaves it behind where g + a_p + γ·v_p falls to zero, not where a_p = −g. A plastic
/// disk (α_b = 0) on a Γ = 2, 10 Hz piston with γ = 30 /s comes to rest every period and
/// is released; at each release the push, from the piston's height and velocity seen in
/// 10 µs steps, is within 1 % of g of zero. (Before, released where a_p = −g, γ·v_p ≈
/// 0.83 g still pressed it on: release and landing alternated at one instant until the
/// stall watch stopped the run at t = 0.11 s.)
#[test]
fn the_piston_releases_a_disk_where_gravity_and_drag_no_longer_press_it() {
    let g = 9810.0;
    let omega = 2.0 * std::f64::consts::PI * 10.0;
    let gamma = 30.0;
    let p = SimParams {
        n: 1,
        lx: 20.0,
        ly: 60.0,
        gravity: Gravity::Fixed(g),
        base: BaseModel::Piston,
        freq: 10.0,
        amp: 2.0 * g / (omega * omega),
        alpha_b: 0.0,
        alpha_w: 0.5,
        friction: gamma,
        init_t: Some(10.0),
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 3).expect("valid");
    let dt = 1e-5;
    let (mut was_resting, mut h_before) = (false, sim.base_height());
    let mut releases = Vec::new();
    while sim.time() < 2.0 {
        let end = sim.run(sim.time() + dt, 1_000_000, &mut NoSampler);
        assert_eq!(end, RunEnd::Time, "t = {}: {:?}", sim.time(), sim.stall());
        let h = sim.base_height();
        let resting = sim.resting() > 0;
        if was_resting && !resting {
            let vp = (h - h_before) / dt;
            let push = g - omega * omega * h + gamma * vp;
            releases.push((sim.time(), push));
        }
        (was_resting, h_before) = (resting, h);
    }
    assert!(
        releases.len() >= 10,
        "released only {} times: {releases:?}",
        releases.len()
    );
    for &(t, push) in &releases {
        assert!(
            push.abs() < 0.01 * g,
            "released at t = {t} s with a push of {push} mm/s²"
        );
    }
}

/// Checks the running sums against the disks at every sample: kinetic energy and summed
/// height, to 1e-9 relative; counts the samples and the disks seen at rest.
struct SumsAgree {
    next: f64,
    samples: u32,
    max_resting: usize,
}

impl Sampler for SumsAgree {
    fn next_sample_time(&self) -> f64 {
        self.next
    }
    fn sample(&mut self, sim: &Simulation) {
        let obs = sim.observables().expect("enabled");
        let mut height = 0.0;
        sim.for_each_disk(|_, y, _, _| height += y);
        let kinetic = sim.kinetic_energy();
        let t = sim.time();
        assert!(
            (obs.kinetic - kinetic).abs() <= 1e-9 * kinetic.abs().max(1.0),
            "t = {t}: running kinetic {} against {kinetic}",
            obs.kinetic
        );
        assert!(
            (obs.height - height).abs() <= 1e-9 * height.abs().max(1.0),
            "t = {t}: running height {} against {height}",
            obs.height
        );
        self.samples += 1;
        self.max_resting = self.max_resting.max(sim.resting());
        self.next += 1e-3;
    }
}

/// The running sums are moved on only where they change or are read (velocity jumps,
/// disks coming to rest and taking off, samples, a run's end): in a pile on a Γ = 2, 10 Hz
/// piston, whose disks rest, ride and are released every period, they agree with the
/// disks at every millisecond and at the end of every run (a take-off that does not first
/// bring the sums to its time leaves them 6e-6 off by t = 0.073 s; a sample that does not,
/// 30 % off at once).
#[test]
fn running_sums_follow_disks_that_rest_ride_and_take_off() {
    let mut sim = Simulation::new(pile_on_piston(120, 15.0, 10.0, 2.0), 2).expect("valid");
    sim.enable_observables();
    let mut check = SumsAgree {
        next: 0.0,
        samples: 0,
        max_resting: 0,
    };
    for k in 1..=5 {
        let end = sim.run(0.1 * k as f64, 20_000_000, &mut check);
        assert_eq!(end, RunEnd::Time, "{:?}", sim.stall());
        let obs = *sim.observables().expect("enabled");
        let kinetic = sim.kinetic_energy();
        assert!(
            (obs.kinetic - kinetic).abs() <= 1e-9 * kinetic.max(1.0),
            "after run {k}: {} against {kinetic}",
            obs.kinetic
        );
    }
    assert!(check.samples >= 500, "{} samples", check.samples);
    assert!(
        check.max_resting >= 20,
        "at most {} disks at rest",
        check.max_resting
    );
}
