//! Issue 13: the ways simulated time could stop, or a disk bounce in mid-air, each with the
//! smallest state that shows it. Every run here has an event budget far above what the
//! case needs, and a case that would spin without using its budget runs on a thread with
//! a wall-clock limit, so a regression fails instead of hanging.

use std::sync::mpsc;
use std::time::Duration;

use grainbox_core::effects::LocalKind;
use grainbox_core::{
    BaseModel, Gravity, NoSampler, RunEnd, Sampler, SimParams, Simulation, TopModel,
};

/// Runs `f` on its own thread; fails if it has not returned after `seconds` wall seconds.
fn within<T: Send + 'static>(seconds: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(seconds))
        .unwrap_or_else(|_| panic!("did not return within {seconds} s: the clock is stuck"))
}

/// No gravity, elastic everything: a box where only the disks given move.
fn empty_box(lx: f64, ly: f64) -> SimParams {
    SimParams {
        lx,
        ly,
        gravity: Gravity::Fixed(0.0),
        alpha: 1.0,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        ..SimParams::default()
    }
}

/// Hole 1: a touching pair moving almost sideways, whose approach test (the sign of
/// `dx·dvx + dy·dvy`) says "approaching" while the normal velocity of the bounce, rounded
/// apart, says "separating". Found by a search over random touching pairs; the overlap is
/// 2e-16 mm. Before the fix the bounce did nothing and the pair was predicted again at
/// t = 0, forever.
#[test]
fn touching_pair_moving_sideways_collides_at_most_once() {
    let disks = [
        (10.592630355832616, 10.568692179004088, 0.0, 0.0),
        (
            9.770957957372385,
            11.138652238664948,
            -22.134973800419463,
            -31.910476364373995,
        ),
    ];
    let mut sim = Simulation::from_disks(empty_box(40.0, 40.0), 1, &disks).expect("valid");
    let end = sim.run(0.1, 100_000, &mut NoSampler);
    assert_eq!(
        end,
        RunEnd::Time,
        "stuck at t = {}: {:?}",
        sim.time(),
        sim.counters()
    );
    assert!(sim.counters().disk_disk <= 1, "{:?}", sim.counters());
    assert!(sim.validate().is_clean(), "{:?}", sim.validate());
}

/// Hole 1, second form: a touching pair flying at 1000 mm/s whose approach speed
/// (4e-14 mm/s) is below the velocities' rounding step, so that the bounce's kick rounds
/// away and leaves both velocities exactly as they were.
#[test]
fn kick_below_the_rounding_step_still_separates_the_pair() {
    let disks = [
        (
            10.896283412460498,
            10.670304747771777,
            -495.94470063230034,
            -868.3541062923225,
        ),
        (
            11.105698920360231,
            9.69247800184431,
            -491.43938053608156,
            -867.3892279024338,
        ),
    ];
    let mut sim = Simulation::from_disks(empty_box(40.0, 40.0), 1, &disks).expect("valid");
    let end = sim.run(0.1, 100_000, &mut NoSampler);
    assert_eq!(
        end,
        RunEnd::Time,
        "stuck at t = {}: {:?}",
        sim.time(),
        sim.counters()
    );
    assert!(sim.validate().is_clean(), "{:?}", sim.validate());
}

/// Hole 2: nothing will ever happen (no gravity, an open top, a disk at rest): every
/// event time is infinite. `run_events` must return at once, and a run to a finite time
/// must get there.
#[test]
fn run_returns_when_nothing_ever_happens() {
    let p = SimParams {
        top: TopModel::Open,
        ..empty_box(20.0, 20.0)
    };
    let (end_events, end_time, t) = within(10, move || {
        let mut sim = Simulation::from_disks(p, 1, &[(5.0, 5.0, 0.0, 0.0)]).expect("valid");
        let a = sim.run(f64::INFINITY, 1000, &mut NoSampler);
        let b = sim.run(3.0, 1000, &mut NoSampler);
        (a, b, sim.time())
    });
    assert_eq!(end_events, RunEnd::Idle);
    assert_eq!(end_time, RunEnd::Time);
    assert_eq!(t, 3.0);
}

/// Hole 3: without gravity a disk inside the piston's band that drifts up out of it never
/// touches the piston. The old search walked a span of 1e12 s in at most 10 000 steps and
/// then returned the time it had reached, where the disk was bounced far above the piston.
#[test]
fn piston_search_never_bounces_a_disk_in_mid_air() {
    let p = SimParams {
        base: BaseModel::Piston,
        amp: 1.85,
        freq: 45.0,
        ..empty_box(40.0, 600.0)
    };
    // Bottom 1e-7 mm below the band's top (y = amp), rising at 1e-3 mm/s: it leaves the
    // band before the piston comes up that far.
    let y = 0.5 + 1.85 - 1e-7;
    let mut sim = Simulation::from_disks(p, 1, &[(20.0, y, 0.0, 1e-3)]).expect("valid");
    sim.run(100.0, 100_000, &mut NoSampler);
    let (_, _, _, vy) = sim.disk(0);
    assert_eq!(
        sim.counters().local(LocalKind::Base),
        0,
        "{:?}",
        sim.counters()
    );
    assert_eq!(vy, 1e-3, "the disk was bounced at t ≤ {}", sim.time());
}

/// A dissipative scene (α = 0.5) on an elastic floor under g = 9810 mm/s² with one disk at
/// rest on the floor.
fn resting_on_the_floor(tc: f64) -> Simulation {
    let p = SimParams {
        gravity: Gravity::Fixed(9810.0),
        alpha: 0.5,
        tc,
        ..empty_box(40.0, 40.0)
    };
    Simulation::from_disks(p, 1, &[(20.0, 0.5, 0.0, 0.0)]).expect("valid")
}

/// Hole 4: a disk at rest on the floor hopped once per tc (1e5 events per simulated
/// second at the default tc, 1e9 with tc = 0). At rest it costs no events at all.
#[test]
fn disk_at_rest_on_the_floor_costs_no_events() {
    for tc in [1e-5, 0.0] {
        let mut sim = resting_on_the_floor(tc);
        let end = sim.run(10.0, 1000, &mut NoSampler);
        assert_eq!(
            end,
            RunEnd::Time,
            "tc = {tc}: only {} s in 1000 events ({:?})",
            sim.time(),
            sim.counters()
        );
        assert!(sim.counters().total() < 10, "{:?}", sim.counters());
        assert_eq!(sim.disk(0), (20.0, 0.5, 0.0, 0.0));
    }
}

/// Hole 4, on a wall: with tc = 0 a disk sliding down an outward-leaning dissipative wall
/// hopped every 1 ns. It now hops at least as long as the guards' rest speed allows and
/// reaches the floor.
#[test]
fn disk_sliding_down_an_outward_leaning_wall_keeps_time_moving() {
    let p = SimParams {
        gravity: Gravity::Fixed(9810.0),
        alpha_w: 0.5,
        wall_angle: -12.0,
        tc: 0.0,
        ..empty_box(40.0, 60.0)
    };
    // Touching the left wall 30 mm up, at rest.
    let phi = -12f64.to_radians();
    let (y, nx, ny) = (30.0, libm::cos(phi), -libm::sin(phi));
    let x = (0.5 + 1e-12 - ny * y) / nx;
    let mut sim = Simulation::from_disks(p, 1, &[(x, y, 0.0, 0.0)]).expect("valid");
    let end = sim.run(1.0, 100_000, &mut NoSampler);
    assert_eq!(
        end,
        RunEnd::Time,
        "only {} s in 1e5 events ({:?})",
        sim.time(),
        sim.counters()
    );
    assert!(sim.validate().is_clean(), "{:?}", sim.validate());
}

/// Hole 5: the minimum-speed guard gave a disk at rest on the elastic floor ½·g·tc of
/// upward speed at every contact. At rest it keeps exactly the energy it had.
#[test]
fn disk_at_rest_gains_no_energy() {
    let mut sim = resting_on_the_floor(1e-5);
    let e0 = sim.kinetic_energy() + sim.potential_energy();
    sim.run(1.0, u64::MAX, &mut NoSampler);
    let e1 = sim.kinetic_energy() + sim.potential_energy();
    assert_eq!(e1, e0, "energy {e0} → {e1}");
}

/// A sampler that asks for the same instant forever: the run must stop with a stall
/// naming it, not spin.
struct Stuck;

impl Sampler for Stuck {
    fn next_sample_time(&self) -> f64 {
        0.0
    }
    fn sample(&mut self, _sim: &Simulation) {}
}

/// The stall detector: a run whose clock does not move for more than the documented
/// number of events stops with [`RunEnd::Stalled`], and `validate()` says so.
#[test]
fn stall_detector_stops_a_run_whose_clock_does_not_move() {
    let (end, message, clean) = within(10, || {
        let mut sim = Simulation::new(
            SimParams {
                n: 50,
                ..SimParams::default()
            },
            1,
        )
        .expect("valid");
        let end = sim.run(1.0, u64::MAX, &mut Stuck);
        let message = sim.stall().map(|s| s.to_string()).unwrap_or_default();
        (end, message, sim.validate().is_clean())
    });
    assert_eq!(end, RunEnd::Stalled);
    assert!(message.contains("sample"), "{message}");
    assert!(!clean, "validate() reports the stall");
}
