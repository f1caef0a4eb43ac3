//! Progress of long work (`run`, `sweep`, `bench accuracy`, and the figures through
//! [`super::sweep::run_spec`]): simulated time done, members done and an ETA.
//!
//! On a terminal (stderr) it is an indicatif bar; otherwise (CI logs, Slurm) a plain line
//! every `GRAINBOX_PROGRESS_S` wall seconds (default 10; 0 = at every report). Reports
//! come between slices of simulation ([`run_sliced`]), never from inside the event loop,
//! so they cost nothing measurable.

use std::io::IsTerminal as _;
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use grainbox_core::{RunEnd, Sampler, Simulation};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Simulated seconds run between two progress reports, s. A slice boundary changes no
/// trajectory (a run stopped at a time and continued does the same events), and the
/// boundaries are fixed simulated times, so results do not depend on the wall clock.
pub const SLICE: f64 = 1.0;

/// Default interval of the plain lines when stderr is not a terminal, wall s.
pub const PLAIN_EVERY: f64 = 10.0;

/// What the work is counted in.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Unit {
    /// Simulated time, counted in µs.
    SimTime,
    /// Events.
    Events,
}

/// A progress report shared by the threads of one command (cheap to clone).
#[derive(Clone)]
pub struct Progress {
    inner: Arc<Inner>,
}

struct Inner {
    what: String,
    unit: Unit,
    /// Work to do, in µs of simulated time or events.
    total: u64,
    done: AtomicU64,
    members: usize,
    members_done: AtomicUsize,
    bar: Option<ProgressBar>,
    /// Plain mode: when the last line was printed.
    last_line: Mutex<Instant>,
    every: Duration,
    start: Instant,
}

impl Progress {
    /// Progress over `total` simulated seconds of work, named `what` (e.g. `grainbox
    /// run`), with `members` members to do (0: no member count is shown).
    pub fn sim_time(what: &str, total: f64, members: usize) -> Self {
        Self::new(what, Unit::SimTime, (total.max(0.0) * 1e6) as u64, members)
    }

    /// Progress over `total` events, named `what`.
    pub fn events(what: &str, total: u64) -> Self {
        Self::new(what, Unit::Events, total, 0)
    }

    /// Progress that shows nothing (for callers that report otherwise).
    pub fn hidden() -> Self {
        let mut p = Self::new("", Unit::SimTime, 0, 0);
        if let Some(inner) = Arc::get_mut(&mut p.inner) {
            inner.bar = Some(ProgressBar::hidden());
            inner.every = Duration::MAX;
        }
        p
    }

    fn new(what: &str, unit: Unit, total: u64, members: usize) -> Self {
        let terminal = std::io::stderr().is_terminal();
        Self::drawn_to(
            what,
            unit,
            total,
            members,
            terminal.then(ProgressDrawTarget::stderr),
        )
    }

    /// Progress drawn as a bar to `target`, or in plain lines on stderr without one.
    fn drawn_to(
        what: &str,
        unit: Unit,
        total: u64,
        members: usize,
        target: Option<ProgressDrawTarget>,
    ) -> Self {
        let bar = target.map(|target| {
            let bar = ProgressBar::with_draw_target(Some(total), target);
            let style = ProgressStyle::with_template(
                "{prefix} [{bar:30}] {percent:>3}% {msg} ({elapsed} gone, ETA {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
            bar.set_style(style);
            bar.set_prefix(what.to_owned());
            bar
        });
        let every = std::env::var("GRAINBOX_PROGRESS_S")
            .ok()
            .and_then(|s| s.trim().parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(PLAIN_EVERY);
        let start = Instant::now();
        let p = Self {
            inner: Arc::new(Inner {
                what: what.to_owned(),
                unit,
                total,
                done: AtomicU64::new(0),
                members,
                members_done: AtomicUsize::new(0),
                bar,
                last_line: Mutex::new(start),
                every: Duration::from_secs_f64(every),
                start,
            }),
        };
        p.refresh(false);
        p
    }

    /// Reports `dt` more simulated seconds done.
    pub fn add_sim_time(&self, dt: f64) {
        self.add((dt.max(0.0) * 1e6) as u64);
    }

    /// Reports `n` more events done.
    pub fn add_events(&self, n: u64) {
        self.add(n);
    }

    fn add(&self, n: u64) {
        self.inner.done.fetch_add(n, Ordering::Relaxed);
        self.refresh(false);
    }

    /// Reports one more member done, with a line that says how it went (printed above the
    /// bar, or as it is).
    pub fn member_done(&self, line: &str) {
        self.inner.members_done.fetch_add(1, Ordering::Relaxed);
        self.println(line);
        self.refresh(false);
    }

    /// Prints `line` to stderr without breaking the bar.
    pub fn println(&self, line: &str) {
        match &self.inner.bar {
            Some(bar) if bar.is_hidden() => {}
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    /// Removes the bar (plain mode: prints nothing more).
    pub fn finish(&self) {
        if let Some(bar) = &self.inner.bar {
            bar.finish_and_clear();
        }
    }

    /// "12.5/400 simulated s, 3/15 members" (or "… events").
    fn message(&self) -> String {
        let i = &self.inner;
        let done = i.done.load(Ordering::Relaxed).min(i.total);
        let work = match i.unit {
            Unit::SimTime => format!(
                "{:.1}/{:.1} simulated s",
                done as f64 / 1e6,
                i.total as f64 / 1e6
            ),
            Unit::Events => format!("{done}/{} events", i.total),
        };
        if i.members == 0 {
            work
        } else {
            format!(
                "{work}, {}/{} members",
                i.members_done.load(Ordering::Relaxed),
                i.members
            )
        }
    }

    fn refresh(&self, force: bool) {
        let i = &self.inner;
        let done = i.done.load(Ordering::Relaxed).min(i.total);
        if let Some(bar) = &i.bar {
            // The message first: setting the position may draw the bar.
            bar.set_message(self.message());
            bar.set_position(done);
            return;
        }
        let Ok(mut last) = i.last_line.lock() else {
            return;
        };
        let now = Instant::now();
        if !force && now.duration_since(*last) < i.every {
            return;
        }
        *last = now;
        let gone = now.duration_since(i.start).as_secs_f64();
        let fraction = if i.total > 0 {
            done as f64 / i.total as f64
        } else {
            1.0
        };
        let eta = if fraction > 0.0 && fraction < 1.0 {
            format!(", ETA {}", human(gone * (1.0 / fraction - 1.0)))
        } else {
            String::new()
        };
        eprintln!(
            "{}: {:.0} %, {} ({} gone{eta})",
            i.what,
            100.0 * fraction,
            self.message(),
            human(gone)
        );
    }
}

/// "1 h 02 min", "3 min 05 s", "12 s".
fn human(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, s % 3600 / 60),
    }
}

/// Runs `sim` until simulated time `t_end` (s) with `sampler`, in [`SLICE`]s of simulated
/// time, reporting each slice to `progress`. Stops early where [`Simulation::run`] would
/// (a stall, or nothing left to happen) and returns what stopped it.
pub fn run_sliced(
    sim: &mut Simulation,
    t_end: f64,
    sampler: &mut dyn Sampler,
    progress: &Progress,
) -> RunEnd {
    loop {
        let t = sim.time();
        let next = (t + SLICE).min(t_end);
        let end = sim.run(next, u64::MAX, sampler);
        progress.add_sim_time(sim.time() - t);
        if end != RunEnd::Time || next >= t_end {
            return end;
        }
    }
}

/// Runs `sim` for `events` events with `sampler`, in slices of a million events, reporting
/// each slice to `progress`.
pub fn run_events_sliced(
    sim: &mut Simulation,
    events: u64,
    sampler: &mut dyn Sampler,
    progress: &Progress,
) -> RunEnd {
    const EVENTS: u64 = 1_000_000;
    let mut left = events;
    loop {
        let n = left.min(EVENTS);
        let before = sim.counters().total();
        let end = sim.run(f64::INFINITY, n, sampler);
        let did = sim.counters().total() - before;
        progress.add_events(did);
        left = left.saturating_sub(n);
        if end != RunEnd::Events || left == 0 {
            return end;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_a_person_would_say_them() {
        assert_eq!(human(12.4), "12 s");
        assert_eq!(human(185.0), "3 min 05 s");
        assert_eq!(human(3720.0), "1 h 02 min");
    }

    /// A terminal that keeps what is written to it.
    #[derive(Clone, Debug, Default)]
    struct Recorder(Arc<Mutex<String>>);

    impl Recorder {
        fn text(&self) -> String {
            self.0.lock().map(|t| t.clone()).unwrap_or_default()
        }
        fn push(&self, s: &str) -> std::io::Result<()> {
            if let Ok(mut t) = self.0.lock() {
                t.push_str(s);
            }
            Ok(())
        }
    }

    impl indicatif::TermLike for Recorder {
        fn width(&self) -> u16 {
            200
        }
        fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn write_line(&self, s: &str) -> std::io::Result<()> {
            self.push(s)?;
            self.push("\n")
        }
        fn write_str(&self, s: &str) -> std::io::Result<()> {
            self.push(s)
        }
        fn clear_line(&self) -> std::io::Result<()> {
            self.push("<clear>")
        }
        fn flush(&self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// On a terminal: a bar with the simulated time done, the members done and an ETA,
    /// the members' lines above it, and nothing left when it is done.
    #[test]
    fn the_bar_shows_simulated_time_members_and_an_eta() {
        let term = Recorder::default();
        let target = ProgressDrawTarget::term_like_with_hz(Box::new(term.clone()), 200);
        let p = Progress::drawn_to("grainbox sweep", Unit::SimTime, 10_000_000, 3, Some(target));
        p.add_sim_time(4.0);
        std::thread::sleep(Duration::from_millis(20));
        p.member_done("grainbox sweep: a done");
        std::thread::sleep(Duration::from_millis(20));
        p.add_sim_time(0.5);
        let screen = term.text();
        assert!(screen.contains("grainbox sweep: a done"), "{screen}");
        // The last drawing of the bar (each is cleared before the next).
        let bar = screen
            .rsplit("<clear>")
            .find(|l| l.contains("grainbox sweep ["))
            .unwrap_or_else(|| panic!("no bar in {screen}"));
        assert!(
            bar.contains(" 45% 4.5/10.0 simulated s, 1/3 members") && bar.contains("ETA"),
            "{bar}"
        );
        p.finish();
        assert!(
            term.text().ends_with("<clear>"),
            "the bar is left: {}",
            term.text()
        );
    }

    /// A run cut into slices does exactly the events of one run to the same time.
    #[test]
    fn slices_change_no_trajectory() {
        let params = grainbox_core::SimParams {
            n: 100,
            ..Default::default()
        };
        let mut whole = Simulation::new(params, 3).expect("a simulation");
        let mut sliced = whole.clone();
        whole.advance(2.5);
        let end = run_sliced(
            &mut sliced,
            2.5,
            &mut grainbox_core::NoSampler,
            &Progress::hidden(),
        );
        assert_eq!(end, RunEnd::Time);
        assert_eq!(whole.counters().total(), sliced.counters().total());
        assert_eq!(whole.time(), sliced.time());
    }
}
