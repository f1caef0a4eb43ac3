//! Counts of the evaluations each effect makes, for the tests that check "an effect that
//! is off costs nothing" without a clock (`tests/eval_counts.rs`). Only with the feature
//! `eval-counts`: without it `count_eval!` expands to nothing, so a normal build has no
//! counter at all. The counts are per thread (tests run in parallel).

/// What an effect evaluates, one counter each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Eval {
    /// A disk-disk contact that consults the collapse guards for α < 1.
    DiskRestitution,
    /// A side-wall contact that consults the collapse guards for α_w < 1.
    WallRestitution,
    /// A contact search against a leaning side wall (wall_angle ≠ 0).
    TiltedWall,
    /// A speed drawn from the thermal base's flux distribution.
    ThermalDraw,
    /// A contact search against the piston.
    PistonSearch,
    /// A contact search against the top wall.
    TopWall,
    /// The drag factors of a flight under friction (γ > 0).
    Drag,
    /// A step of the time-stepped friction dynamics.
    FrictionTick,
    /// A landing that looks for supports to rest on (resting contacts on).
    Resting,
}

impl Eval {
    /// Every counter, in the order of [`counts`].
    pub const ALL: [Eval; 9] = [
        Eval::DiskRestitution,
        Eval::WallRestitution,
        Eval::TiltedWall,
        Eval::ThermalDraw,
        Eval::PistonSearch,
        Eval::TopWall,
        Eval::Drag,
        Eval::FrictionTick,
        Eval::Resting,
    ];
}

#[cfg(feature = "eval-counts")]
thread_local! {
    static COUNTS: std::cell::Cell<[u64; 9]> = const { std::cell::Cell::new([0; 9]) };
}

/// Adds one evaluation of `e` (feature `eval-counts`).
#[cfg(feature = "eval-counts")]
pub fn add(e: Eval) {
    COUNTS.with(|c| {
        let mut a = c.get();
        a[e as usize] += 1;
        c.set(a);
    });
}

/// The evaluations counted on this thread since the last [`reset`], in the order of
/// [`Eval::ALL`] (all zero without the feature `eval-counts`).
pub fn counts() -> [u64; 9] {
    #[cfg(feature = "eval-counts")]
    return COUNTS.with(|c| c.get());
    #[cfg(not(feature = "eval-counts"))]
    [0; 9]
}

/// Sets this thread's counts to zero.
pub fn reset() {
    #[cfg(feature = "eval-counts")]
    COUNTS.with(|c| c.set([0; 9]));
}

/// Counts one evaluation of an [`Eval`], if the condition after it holds (feature
/// `eval-counts`; nothing at all otherwise, the condition not even evaluated).
macro_rules! count_eval {
    ($e:expr) => {
        #[cfg(feature = "eval-counts")]
        $crate::evals::add($e);
    };
    ($e:expr, if $c:expr) => {
        #[cfg(feature = "eval-counts")]
        if $c {
            $crate::evals::add($e);
        }
    };
}
pub(crate) use count_eval;
