//! Time-averaged hydrodynamic fields on a grid of square cells: packing fraction ν,
//! mean velocity u, granular temperature T, with standard errors that account for time
//! correlation. Four parts: the cells and their accessible areas (`grid.rs`), the
//! snapshot sampler ([`FieldSampler`], `sampler.rs`), the statistics (`jackknife.rs`) and
//! the result ([`Fields`], [`Convergence`], `result.rs`).
//!
//! # How the averages are taken
//! [`FieldSampler`] is a [`grainbox_core::Sampler`]: the simulation stops it every `dt` seconds (at
//! t₀ + (k + ½)·dt, between events, with every disk at its exact position) and it bins
//! the disk centres into the cells. A cell's averages are pooled over all disk-samples
//! that fell into it:
//! - N = Σ 1 / M, the mean number of centres in the cell (M = number of snapshots);
//! - ν = N·(π/4)/A with A the cell's *accessible* area: the part of the cell where a
//!   centre can be (inside the walls by at least the radius 0.5 mm, above the base by
//!   the radius, below the top wall by the radius), so that ν is unbiased in cells cut
//!   by a wall;
//! - u = Σ v / Σ 1 (mm/s), the number-weighted (= mass-weighted) mean velocity;
//! - T = (Σ|v|²/Σ 1 − |u|²)/2 + (se(u_x)² + se(u_y)²)/2, mm²/s² (the second term
//!   removes the bias of a variance taken around an estimated mean, with the correlated
//!   standard error of u measured below).
//!
//! Snapshots every `dt` instead of an exact time-weighted occupancy: a snapshot average is
//! an unbiased estimator of the time average, and once `dt` is well below the time a
//! disk needs to cross a cell (cell/√T ≈ 0.03 s for 10 mm cells in the experiment) it is
//! as good as the exact one. An exact occupancy integral would need a hook at every event
//! for hardly less error, so the default is [`DEFAULT_DT`] = 10 ms: at that interval the
//! errors are hardly larger than the exact average's, at a small fraction of its cost
//! (the measurement: `docs/benchmarks.md`, "Field sampling interval"). A snapshot costs
//! O(N) and needs nothing from the event loop.
//!
//! # Standard errors (batch means, jackknife)
//! Samples are grouped into consecutive time batches. In [`Averaging::Cumulative`] the
//! first batch lasts [`FIRST_BATCH`] s; whenever [`MAX_BATCHES`] batches are complete,
//! neighbours are merged pairwise and the batch length doubles, so after the first
//! 6.4 s there are always between 16 and 32 batches and they grow with the run
//! (≈ span/24), long compared with the flow's correlation time once the run is long. Every reported error
//! is a delete-one-batch jackknife (Busing, Meijer & van der Leeden 1999, for unequal
//! batch lengths) of the estimator itself, so ratios (u = Σv/Σ1, T) and derived
//! quantities (ψ, intensities) are handled without linearisation. Errors from runs
//! shorter than ~10 correlation times are underestimated, slightly after 10 s of the
//! `experiment` scene (the check against the spread across seeds: `docs/benchmarks.md`,
//! "Jackknife errors against the spread across seeds").
//!
//! # Validity
//! A cell is `valid` when its accessible area is at least [`MIN_AREA_FRACTION`] of a
//! cell, it has at least [`MIN_SAMPLES`] disk-samples, and its jackknife errors are
//! defined (data in at least two batches). u, T and their errors are NaN in invalid
//! cells (not guessed); ν is reported wherever a cell has accessible area (zero counts
//! over a long time is a measurement: ν ≈ 0).

mod bands;
mod grid;
mod jackknife;
mod result;
mod sampler;

pub use grid::{DEFAULT_CELL, MAX_CELLS, MIN_AREA_FRACTION};
pub use jackknife::{MIN_SAMPLES, jackknife_se};
pub use result::{Convergence, Fields, RELIABLE};
pub use sampler::{
    Averaging, DEFAULT_DT, FIRST_BATCH, FieldConfig, FieldSampler, FieldSet, MAX_BATCHES,
    WINDOW_BLOCKS,
};
