//! The streaming session: a record solved one row at a time, for any channel count and either
//! gyro output, by the method asked for. The batch solve ([`crate::solve()`]) and `solve --follow`
//! are both this machine.
//!
//! - Rates go to one [`NorthFinder`] per solved channel.
//! - Increments first pass the channel's [`Midpoints`]: row k, with row k − 1, becomes one
//!   sample at the middle of its interval (see [`northfinder_core::increments`]); the first row
//!   is held until the second arrives.
//! - A triad's channels are solved side by side and combined after every revolution and at the
//!   end ([`crate::triad::combine`]), or one pairing is solved alone ([`Pairing::Pair`]).
//!
//! - Every row is first screened ([`crate::checks::screen`]): gaps in the time column are
//!   counted, and a row whose readings jump out of their neighbours (a spike) is left out, which
//!   costs only that sample. The decision for a row waits for the two after it (the first 64
//!   rows wait for the readings' scale).
//! - Every estimate is checked against the physics the record must carry
//!   ([`crate::checks::physics`]): refused when the record cannot be what its header says,
//!   warned of when the answer is degraded.
//!
//! - Several methods can solve one record together ([`solve_each`]): what the rows alone decide
//!   (the screen, the phase check, the midpoints) is done once, in the session's front, and
//!   each method's finders are fed from it; each answer is the one the method's own session
//!   gives.
//!
//! Row indices in errors are 0-based indices of the rows pushed, in both gyro modes (in
//! increment mode midpoint k comes from rows k − 1 and k and is reported as row k).

use northfinder_core::increments::Midpoints;
use northfinder_core::solve::Problem;
use northfinder_core::{Error, NorthFinder, Solution};

use crate::checks::screen::GAP_FACTOR;
use crate::checks::{phase, physics, Phase, Rest, Screen, Screened, Warning};
use crate::method::Method;
use crate::record::{Channels, GyroOutput, Layout, Row};
use crate::setup::Setup;
use crate::SolveError;

/// Which of a record's channels are solved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Pairing {
    /// Every channel: a pair's one, or a triad's three combined.
    #[default]
    All,
    /// One gyro with one accelerometer of a triad (0-based channels, each 0…2).
    Pair {
        /// The gyro's channel.
        gyro: usize,
        /// The accelerometer's channel.
        accel: usize,
    },
}

impl Pairing {
    /// The (gyro, accelerometer) channels solved for a record of `channels`, checked.
    pub fn pairs(self, channels: Channels) -> Result<Vec<(usize, usize)>, SolveError> {
        match (self, channels) {
            (Pairing::All, c) => Ok((0..c.count()).map(|k| (k, k)).collect()),
            (Pairing::Pair { .. }, Channels::Pair) => Err(SolveError::PairNeedsTriad),
            (Pairing::Pair { gyro, accel }, Channels::Triad) if gyro < 3 && accel < 3 => {
                Ok(vec![(gyro, accel)])
            }
            (Pairing::Pair { gyro, accel }, Channels::Triad) => {
                Err(SolveError::NoSuchPair { gyro, accel })
            }
        }
    }
}

/// An answer with what it was checked for.
#[derive(Clone, Debug, PartialEq)]
pub struct Assessed {
    /// The answer.
    pub solution: Solution,
    /// What it stands with.
    pub warnings: Vec<Warning>,
    /// What the screen saw of the rows.
    pub screened: Screened,
}

/// The rows the channels have been fed, by their index in the record: the finders count only
/// those, so their errors are named by this map (of the last few: an error names the row just
/// fed).
#[derive(Clone, Copy, Debug, Default)]
struct Fed {
    rows: [usize; 8],
    count: usize,
    /// The last row fed's time.
    time: Option<f64>,
    /// Its encoder reading, and the encoder's step before it (the short way round) and that
    /// step's interval, for the turn across a gap.
    encoder: f64,
    step: (f64, f64),
}

impl Fed {
    fn push(&mut self, index: usize, time: f64, encoder: f64) {
        self.rows[self.count % 8] = index;
        self.count += 1;
        if let Some(t) = self.time {
            self.step = (encoder - self.encoder, time - t);
        }
        self.time = Some(time);
        self.encoder = encoder;
    }

    /// The platform's turn across a gap of `seconds` at the rate before it, rad, where it is
    /// more than the core can bridge (the encoder, read the short way round, cannot tell whole
    /// turns across it: a 300-s gap at 5 °/s is 1500°, which its readings show as 60°, or as
    /// nothing).
    fn turn_across(&self, seconds: f64) -> Option<f64> {
        let (d, dt) = self.step;
        let turn = northfinder_core::angle::short(d) / dt * seconds;
        (dt > 0.0 && turn.abs() > northfinder_core::finder::MAX_STEP).then_some(turn)
    }

    /// The record's row of the finders' sample `k`.
    fn row(&self, k: usize) -> usize {
        if k < self.count && self.count - k <= 8 {
            self.rows[k % 8]
        } else {
            k
        }
    }
}

/// A record being solved, one row at a time (see the module docs).
#[derive(Clone, Debug)]
pub struct Session {
    front: Front,
    solver: Solver,
}

/// What every method's solve of a record shares: the rows' screen, and what is fed from it.
#[derive(Clone, Debug)]
struct Front {
    layout: Layout,
    setup: Setup,
    /// The rows at rest at the record's ends, left out before the screen.
    rest: Rest,
    screen: Screen,
    feed: Feed,
    rows: usize,
    /// The last row pushed, and how many rows repeated the row before them to the bit.
    last: Option<Row>,
    duplicates: usize,
}

/// What takes the rows the screen lets through to the solvers: the accelerometer's phase, the
/// increments' midpoints, and the map of the rows fed (apart from the screen, so that the
/// screen can call it while it holds its own rows).
#[derive(Clone, Debug)]
struct Feed {
    gyro: GyroOutput,
    /// The solved channels, (gyro, accelerometer).
    pairs: Vec<(usize, usize)>,
    /// Each solved channel's increments-to-midpoints converter.
    midpoints: Vec<Midpoints>,
    /// The accelerometer's phase against the encoder ([`crate::checks::phase`]).
    phase: Phase,
    /// The record's sampling interval as the screen knew it before the row it is releasing, s.
    interval: f64,
    fed: Fed,
}

/// One method's part of a solve: a finder for each solved channel.
#[derive(Clone, Debug)]
struct Solver {
    method: Method,
    /// One finder a solved channel, in [`Feed::pairs`]' order.
    finders: Vec<NorthFinder>,
    /// Channel 1's problem: what combined channels are solved with.
    problem: Problem,
    revolutions: u32,
    /// The revolutions the row being fed completed (its last channel's count).
    done: Option<u32>,
    /// The error that stopped it, where it runs beside others ([`solve_each`]).
    failed: Option<SolveError>,
}

impl Front {
    fn new(setup: &Setup, layout: Layout, pairing: Pairing) -> Result<Self, SolveError> {
        let pairs = pairing.pairs(layout.channels)?;
        Ok(Self {
            layout,
            setup: *setup,
            rest: Rest::default(),
            screen: Screen::new(
                layout.channels.count(),
                layout.gyro == GyroOutput::Increment,
            ),
            feed: Feed {
                gyro: layout.gyro,
                midpoints: pairs.iter().map(|_| Midpoints::new()).collect(),
                pairs,
                phase: Phase::default(),
                interval: 0.0,
                fed: Fed::default(),
            },
            rows: 0,
            last: None,
            duplicates: 0,
        })
    }

    /// Takes row `line` of its file through the screen, feeding `solvers` the rows it lets
    /// through; an error of the rows themselves is returned, a solver's own is returned when
    /// `alone`, else kept in it.
    fn push_line(
        &mut self,
        row: Row,
        line: u64,
        solvers: &mut [Solver],
        alone: bool,
    ) -> Result<(), SolveError> {
        let index = self.rows;
        self.rows += 1;
        // A row repeated to the bit, its time too (a logger writing a row twice), is left out
        // and counted: a row at the same time with other readings is refused by the core.
        if self.last == Some(row) {
            self.duplicates += 1;
            return Ok(());
        }
        self.last = Some(row);
        let (feed, screen) = (&mut self.feed, &mut self.screen);
        if self.rest.through(row.encoder) {
            return screened(screen, feed, solvers, alone, (index, line, row));
        }
        self.rest.push(index, line, row, &mut |i, l, r| {
            screened(screen, feed, solvers, alone, (i, l, r))
        })
    }

    /// The record has ended: the rows the screen still holds judged and fed.
    fn finish(&mut self, solvers: &mut [Solver], alone: bool) -> Result<(), SolveError> {
        let (feed, screen) = (&mut self.feed, &mut self.screen);
        self.rest
            .finish(&mut |i, l, r| screened(screen, feed, solvers, alone, (i, l, r)))?;
        self.screen.settle();
        self.screen
            .finish(&mut |i, r| feed.push(i, r, solvers, alone))
    }
}

/// Row `index`, from `line`, into the screen, which gives `feed` the rows it lets through.
#[inline]
fn screened(
    screen: &mut Screen,
    feed: &mut Feed,
    solvers: &mut [Solver],
    alone: bool,
    (index, line, row): (usize, u64, Row),
) -> Result<(), SolveError> {
    feed.interval = screen.sampling_interval();
    screen.push(index, line, row, &mut |i, r| {
        feed.push(i, r, solvers, alone)
    })
}

/// Whether an encoder's change in one row, `d` in the column's unit, is one that a column in
/// radians cannot make: more than a turn and the largest step
/// ([`northfinder_core::finder::MAX_STEP`]). A 22-bit encoder's counts step by 582 a row at
/// 5 °/s and 100 Hz; a column of degrees falls by about 360 where it wraps; a column of
/// turns, arriving at `reading`, by about 1 ([`turns_wrap`]).
fn not_radians(d: f64, reading: f64) -> bool {
    d.abs() > core::f64::consts::TAU + northfinder_core::finder::MAX_STEP
        || turns_wrap(reading - d, reading)
}

/// Whether an encoder's readings `from` and `to` in consecutive rows are a column of turns
/// wrapping at 1: from within a step of 1 to within a step of 0, or back (a step of at most
/// [`northfinder_core::finder::MAX_STEP`] is an eighth of a turn).
fn turns_wrap(from: f64, to: f64) -> bool {
    let step = northfinder_core::finder::MAX_STEP / core::f64::consts::TAU;
    let (low, high) = (0.0..=step, 1.0 - step..=1.0);
    (high.contains(&from) && low.contains(&to)) || (low.contains(&from) && high.contains(&to))
}

impl Feed {
    /// Feeds a row the screen let through to every channel of every solver still running.
    fn push(
        &mut self,
        index: usize,
        row: Row,
        solvers: &mut [Solver],
        alone: bool,
    ) -> Result<(), SolveError> {
        let interval = self.interval;
        // The time since the row before, where it is a gap.
        let gap_time = self
            .fed
            .time
            .map(|t| row.time - t)
            .filter(|&dt| interval > 0.0 && dt > GAP_FACTOR * interval);
        if let Some(time) = gap_time {
            if let Some(step) = self.fed.turn_across(time) {
                return Err(SolveError::GapTooLong { index, time, step });
            }
        }
        self.fed.push(index, row.time, row.encoder);
        // The phase fits take an increment as a rate's sample: after a gap, as one sampling
        // interval's (it holds the gap's).
        let gyro = match gap_time {
            Some(time) if self.gyro == GyroOutput::Increment => row.gyro[0] * interval / time,
            _ => row.gyro[0],
        };
        self.phase.add(row.time, row.encoder, row.accel[0], gyro);
        let fed = self.fed;
        let gap = |e: Error| -> SolveError {
            let e = e.with_index(fed.row(e.index().unwrap_or(0)));
            match (e, gap_time) {
                // A step too large after a gap in the time column: rows are missing.
                (Error::EncoderStepTooLarge { index, step }, Some(time)) => {
                    SolveError::GapTooLong { index, time, step }
                }
                // A step no encoder in radians makes: the column's unit is another.
                (Error::EncoderStepTooLarge { index, .. }, _)
                    if not_radians(fed.step.0, fed.encoder) =>
                {
                    SolveError::EncoderUnits {
                        index,
                        step: fed.step.0,
                        turns: turns_wrap(fed.encoder - fed.step.0, fed.encoder),
                    }
                }
                (e, _) => SolveError::Core(e),
            }
        };
        for s in solvers.iter_mut() {
            s.done = None;
        }
        for (c, &(g, a)) in self.pairs.iter().enumerate() {
            let sample = row.sample(g, a);
            match self.gyro {
                GyroOutput::Rate => {
                    for s in solvers.iter_mut() {
                        s.push(c, core::iter::once(sample), &gap, alone)?;
                    }
                }
                GyroOutput::Increment => {
                    let points = self.midpoints[c].push(sample).map_err(gap)?;
                    for s in solvers.iter_mut() {
                        s.push(c, points, &gap, alone)?;
                    }
                }
            }
        }
        for s in solvers.iter_mut() {
            if let Some(n) = s.done {
                s.revolutions = n;
            }
        }
        Ok(())
    }
}

impl Solver {
    /// Pushes one row's `points` into the finder of channel `c` (unless the solver has
    /// stopped), the revolutions they complete its [`Solver::done`]: a finder's error is
    /// returned when the solver runs `alone`, else it stops the solver.
    fn push(
        &mut self,
        c: usize,
        points: impl IntoIterator<Item = northfinder_core::Sample>,
        gap: &impl Fn(Error) -> SolveError,
        alone: bool,
    ) -> Result<(), SolveError> {
        if self.failed.is_some() {
            return Ok(());
        }
        let mut last = None;
        for point in points {
            match self.finders[c].push(point) {
                Ok(n) => last = n.or(last),
                Err(e) if alone => return Err(gap(e)),
                Err(e) => {
                    self.failed = Some(gap(e));
                    return Ok(());
                }
            }
        }
        // The last channel's count of revolutions is the solver's.
        self.done = last;
        Ok(())
    }

    fn new(
        setup: &Setup,
        method: Method,
        layout: Layout,
        pairs: &[(usize, usize)],
    ) -> Result<Self, SolveError> {
        let geometries = setup.channels(layout.channels);
        let finders = pairs
            .iter()
            .map(|&(gyro, accel)| {
                let geometry = northfinder_core::Geometry {
                    gyro: geometries[gyro].gyro,
                    accel: geometries[accel].accel,
                };
                Ok(NorthFinder::new(setup.config_for(method, geometry)?))
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(Self {
            method,
            finders,
            problem: setup.config(method)?.problem,
            revolutions: 0,
            done: None,
            failed: None,
        })
    }

    /// The answer over every whole steady revolution, checked against what `front` saw.
    fn finish(self, front: &Front) -> Result<Assessed, SolveError> {
        if let Some(e) = self.failed {
            return Err(e);
        }
        let solutions = self
            .finders
            .into_iter()
            .map(NorthFinder::finish)
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| front.refusal(e))?;
        front.assess(self.method, combined(solutions, &self.problem)?)
    }
}

impl Front {
    /// The core's refusal of the answer, as the rows explain it: a tilt out of range from an
    /// accelerometer whose mean is not gravity is that (its unit named); too few revolutions
    /// from an encoder whose readings all lie in [0, 1] and travel a turn or more is an encoder
    /// in turns.
    fn refusal(&self, e: Error) -> SolveError {
        match e {
            Error::TiltOutOfRange { .. } => {
                physics::gravity_of_mean(&self.setup, &self.screen.screened())
                    .map_or(SolveError::Core(e), SolveError::Implausible)
            }
            Error::TooFewRevolutions { .. } => physics::encoder_in_turns(&self.screen.screened())
                .map_or(SolveError::Core(e), SolveError::Implausible),
            e => SolveError::Core(e),
        }
    }

    /// A method's combined solution calibrated, and checked against the rows.
    fn assess(&self, method: Method, solution: Solution) -> Result<Assessed, SolveError> {
        let solution = self.setup.calibrated(method, solution)?;
        let d = &solution.demodulation;
        // The rows of the revolutions solved (from the first's midpoint, for increments).
        let turns = f64::from(d.revolutions) * core::f64::consts::TAU / d.mean_rate.abs();
        let span = phase::Span {
            from: d.start_time,
            to: d.start_time + turns,
            rows: d.samples_used,
        };
        let interval = self.screen.sampling_interval();
        let phase = &self.feed.phase;
        let accel = (d.accel_noise, d.accel.in_phase.hypot(d.accel.quadrature));
        let gyro = (d.gyro_noise, d.gyro.in_phase.hypot(d.gyro.quadrature));
        let phases = crate::checks::Phases {
            slip: phase.slip(d.mean_rate, span, interval, accel),
            turned: phase.turned(span, interval, (gyro, accel)),
        };

        // The outliers in the rows solved (a row's time, within a sample of the span).
        let outliers = self
            .screen
            .outliers_within(span.from - interval, span.to + interval);

        assess(
            &self.setup,
            self.layout.gyro,
            solution,
            Screened {
                resting: self.rest.resting(),
                outliers,
                duplicates: self.duplicates,
                ..self.screen.screened()
            },
            phases,
        )
    }
}

impl Session {
    /// A session solving rows laid out as `layout` with `setup` by `method`; the channels of
    /// `pairing`. A method that cannot run one row at a time ([`Method::streams`]) is refused by
    /// name.
    pub fn new(
        setup: &Setup,
        method: Method,
        layout: Layout,
        pairing: Pairing,
    ) -> Result<Self, SolveError> {
        if !method.streams() {
            return Err(SolveError::CannotStream { method });
        }
        setup.check_calibration(method, layout.channels)?;
        let front = Front::new(setup, layout, pairing)?;
        let solver = Solver::new(setup, method, layout, &front.feed.pairs)?;
        Ok(Self { front, solver })
    }

    /// The method being run.
    pub fn method(&self) -> Method {
        self.solver.method
    }

    /// What the rows hold.
    pub fn layout(&self) -> Layout {
        self.front.layout
    }

    /// Rows pushed so far.
    pub fn rows(&self) -> usize {
        self.front.rows
    }

    /// Whole revolutions completed so far in the steady part.
    pub fn revolutions(&self) -> u32 {
        self.solver.finders[0].revolutions()
    }

    /// Feeds one row (as the file's line `rows + 2` would hold it). Returns `Some(n)` when a
    /// revolution completed, n the revolutions so far. An error's index is the row's.
    pub fn push(&mut self, row: Row) -> Result<Option<u32>, SolveError> {
        let line = self.front.rows as u64 + 2;
        self.push_line(row, line)
    }

    /// [`Session::push`] for a row read from `line` of its file (which warnings name).
    pub fn push_line(&mut self, row: Row, line: u64) -> Result<Option<u32>, SolveError> {
        let before = self.solver.revolutions;
        self.front
            .push_line(row, line, core::slice::from_mut(&mut self.solver), true)?;
        let now = self.solver.revolutions;
        Ok((now > before).then_some(now))
    }

    /// The estimate over the whole steady revolutions completed so far, checked.
    pub fn estimate(&self) -> Result<Assessed, SolveError> {
        let solutions = self
            .solver
            .finders
            .iter()
            .map(NorthFinder::estimate)
            .collect::<Result<Vec<_>, _>>()?;
        self.front.assess(
            self.solver.method,
            combined(solutions, &self.solver.problem)?,
        )
    }

    /// The answer over every whole steady revolution, the rows still held judged and fed,
    /// checked.
    pub fn finish(mut self) -> Result<Assessed, SolveError> {
        self.front
            .finish(core::slice::from_mut(&mut self.solver), true)?;
        self.solver.finish(&self.front)
    }
}

/// The rows solved by each streaming method of `methods` at once (in their order), each answer
/// the one its own [`Session`] gives: one screen, one phase check and one set of midpoints for
/// all, each method's finders fed from them. A method's own failure stops it alone; the rows'
/// (a gap too long, a bad increment) stop them all, each with the error its session would give.
pub fn solve_each<I: IntoIterator<Item = Row>>(
    setup: &Setup,
    methods: &[Method],
    layout: Layout,
    pairing: Pairing,
    rows: I,
) -> Vec<Result<Assessed, SolveError>> {
    solve_each_prefixes(setup, methods, layout, pairing, rows, &[usize::MAX])
        .pop()
        .expect("one prefix")
}

/// [`solve_each`] of the first `ends[j]` rows, for each j (`ends` ascending), from one pass
/// over the rows: `answers[j][m]`. A session's state after n rows does not depend on the rows
/// after them (the screen waits for a row's two successors, and a record's end is what
/// [`Session::finish`] is told), so each prefix's answers are a copy of the sessions at its end,
/// finished: what solving that prefix alone gives, bit for bit. An end beyond the rows is the
/// whole record. A duration sweep's records are each other's prefixes (one trial's stream at
/// every length): one pass then solves them all.
pub fn solve_each_prefixes<I: IntoIterator<Item = Row>>(
    setup: &Setup,
    methods: &[Method],
    layout: Layout,
    pairing: Pairing,
    rows: I,
    ends: &[usize],
) -> Vec<Vec<Result<Assessed, SolveError>>> {
    debug_assert!(ends.windows(2).all(|w| w[0] <= w[1]), "ends ascending");
    // Each method's session as it would start alone (its refusal, if any, is its own); the
    // first front serves them all (every front starts the same).
    let mut front = None;
    let (mut solvers, mut refused) = (Vec::new(), Vec::new());
    for &m in methods {
        match Session::new(setup, m, layout, pairing) {
            Ok(session) => {
                front.get_or_insert(session.front);
                solvers.push(session.solver);
                refused.push(None);
            }
            Err(e) => refused.push(Some(e)),
        }
    }
    let Some(mut front) = front else {
        let all_refused: Vec<_> = refused.iter().map(|e| Err(e.expect("refused"))).collect();
        return ends.iter().map(|_| all_refused.clone()).collect();
    };
    let (mut result, mut fed) = (Ok(()), 0usize);
    let mut rows = rows.into_iter();
    let mut answers = Vec::with_capacity(ends.len());
    for (j, &end) in ends.iter().enumerate() {
        while result.is_ok() && fed < end {
            let Some(row) = rows.next() else { break };
            result = front.push_line(row, fed as u64 + 2, &mut solvers, false);
            fed += 1;
        }
        answers.push(if j + 1 == ends.len() {
            finish_each(&mut front, std::mem::take(&mut solvers), &refused, result)
        } else {
            finish_each(&mut front.clone(), solvers.clone(), &refused, result)
        });
    }
    answers
}

/// Each method's answer (`refused` its refusal, if any, the solvers those not refused) once the
/// rows fed so far ended with `result`.
fn finish_each(
    front: &mut Front,
    mut solvers: Vec<Solver>,
    refused: &[Option<SolveError>],
    result: Result<(), SolveError>,
) -> Vec<Result<Assessed, SolveError>> {
    let result = result.and_then(|()| front.finish(&mut solvers, false));
    let mut solved = solvers.into_iter();
    refused
        .iter()
        .map(|refusal| match refusal {
            Some(e) => Err(*e),
            None => {
                let solver = solved.next().expect("a solver a method not refused");
                match result {
                    Err(e) => Err(solver.failed.unwrap_or(e)),
                    Ok(()) => solver.finish(front),
                }
            }
        })
        .collect()
}

/// A solution checked against the physics.
fn assess(
    setup: &Setup,
    gyro: GyroOutput,
    solution: Solution,
    screened: Screened,
    phases: crate::checks::Phases,
) -> Result<Assessed, SolveError> {
    let warnings = physics::check(setup, gyro, &solution, &screened, phases)
        .map_err(SolveError::Implausible)?;
    Ok(Assessed {
        solution,
        warnings,
        screened,
    })
}

/// What checks a solution made apart from the session (the band-pass's, which reads the record
/// whole) as a lock-in's is: the rows, with their file lines, through a session's front that
/// feeds no finder, for what the front sees (the rest at the ends, the screen, a gap across
/// whole turns, the phases of the revolutions solved, the outliers among them); then the same
/// assessment. The rows' first error is kept for [`Checker::assess`].
#[derive(Clone, Debug)]
pub(crate) struct Checker {
    front: Front,
    failed: Option<SolveError>,
}

impl Checker {
    pub(crate) fn new(setup: &Setup, layout: Layout, pairing: Pairing) -> Result<Self, SolveError> {
        Ok(Self {
            front: Front::new(setup, layout, pairing)?,
            failed: None,
        })
    }

    /// Takes row `line` of its file.
    pub(crate) fn push(&mut self, row: Row, line: u64) {
        if self.failed.is_none() {
            self.failed = self.front.push_line(row, line, &mut [], true).err();
        }
    }

    /// `method`'s solution, uncalibrated, checked against the rows pushed.
    pub(crate) fn assess(
        mut self,
        method: Method,
        solution: Solution,
    ) -> Result<Assessed, SolveError> {
        if let Some(e) = self.failed {
            return Err(e);
        }
        self.front.finish(&mut [], true)?;
        self.front.assess(method, solution)
    }
}

/// One channel's solution as it is; several combined ([`crate::triad::combine`]).
pub(crate) fn combined(mut solutions: Vec<Solution>, problem: &Problem) -> Result<Solution, Error> {
    if solutions.len() == 1 {
        return Ok(solutions.remove(0));
    }
    crate::triad::combine(&solutions, problem)
}

#[cfg(test)]
mod tests {
    use super::*;
    use northfinder_core::error::Quantity;
    use northfinder_core::{Geometry, Sample, Site};

    /// The sine method's session of one pair: these tests are about rows, not methods.
    fn run(samples: Vec<Sample>, output: GyroOutput) -> Result<Solution, Error> {
        let unwrap = |e: SolveError| match e {
            SolveError::Core(e) => e,
            e => panic!("{e}"),
        };
        run_session(samples, output).map_err(unwrap)
    }

    /// [`run`], the session's own refusals as they are.
    fn run_session(samples: Vec<Sample>, output: GyroOutput) -> Result<Solution, SolveError> {
        let setup = Setup::new(
            Site {
                latitude: 0.5,
                height: 0.0,
            },
            Geometry::PAPER,
        )
        .unwrap();
        let mut session =
            Session::new(&setup, Method::Sine, Layout::pair(output), Pairing::All).unwrap();
        for s in samples {
            session.push(Row::from(s))?;
        }
        session.finish().map(|a| a.solution)
    }

    /// Steady spin of 0.05° a sample at 100 Hz, the paper's level instrument facing north at
    /// latitude 0.5 rad: what its ideal sensors read (the rows' errors are what the tests are
    /// about; the readings only need to be physical). An increment record's gyro is the rate
    /// times the interval.
    fn samples_of(n: usize, output: GyroOutput) -> Vec<Sample> {
        use northfinder_core::model::Inputs;
        use northfinder_core::{Attitude, SensorAxis};
        let site = Site {
            latitude: 0.5,
            height: 0.0,
        };
        let level = Attitude {
            azimuth: 0.0,
            pitch: 0.0,
            roll: 0.0,
        };
        let inputs = Inputs::at(&site, &level);
        let axis = SensorAxis::PAPER;
        let (step, dt) = (8.726_646_259_971_648e-4, 0.01);
        let rate = step / dt;
        (0..n)
            .map(|k| {
                let alpha = k as f64 * step;
                let gyro = inputs.gyro(&axis, alpha, rate);
                Sample {
                    time: k as f64 * dt,
                    encoder: alpha,
                    gyro: match output {
                        GyroOutput::Rate => gyro,
                        GyroOutput::Increment => gyro * dt,
                    },
                    accel: inputs.accel(&axis, alpha),
                }
            })
            .collect()
    }

    fn samples(n: usize) -> Vec<Sample> {
        samples_of(n, GyroOutput::Rate)
    }

    #[test]
    fn increment_errors_name_the_input_sample() {
        // A turn back by 2.9° (beyond the 2° an encoder's noise may step back), from row `bad`
        // on; and an encoder that repeats one reading for 1001 rows from row `bad`.
        for bad in [100, 500, 999] {
            let mut s = samples(1000);
            for row in &mut s[bad..] {
                row.encoder -= 0.05;
            }
            for output in GyroOutput::ALL {
                let e = run(s.clone(), output).unwrap_err();
                assert_eq!(e, Error::EncoderReversed { index: bad }, "{output:?}");
            }
        }
        // A stop in the middle: the session refuses it at the row the platform turns again,
        // naming the rows it stood still.
        for bad in [100, 1500] {
            let mut s = samples(3000);
            let held = s[bad - 1].encoder;
            for row in &mut s[bad..=bad + 1000] {
                row.encoder = held;
            }
            for output in GyroOutput::ALL {
                let e = run_session(s.clone(), output).unwrap_err();
                assert!(
                    matches!(e, SolveError::Stopped { index, rows: 1001, .. } if index == bad + 1001),
                    "{output:?}: {e:?}"
                );
            }
        }
        // A step of 57° from row 600 on; the same in one reading only, back on the turn in the
        // next, is a read-out's glitch, put back on the turn by the screen.
        let mut s = samples(1000);
        let shift = s[599].encoder + 1.0 - s[600].encoder;
        for row in &mut s[600..] {
            row.encoder += shift;
        }
        let mut glitch = samples(1000);
        glitch[600].encoder = glitch[599].encoder + 1.0;
        for output in GyroOutput::ALL {
            let e = run(s.clone(), output).unwrap_err();
            assert!(
                matches!(e, Error::EncoderStepTooLarge { index: 600, .. }),
                "{output:?}: {e:?}"
            );
            // (Both too short to solve: the same refusal, its count of revolutions from a fit of
            // a seventh of a turn, which a reading's last bit moves.)
            let clean = run(samples(1000), output).unwrap_err();
            let put_back = run(glitch.clone(), output).unwrap_err();
            assert!(
                matches!(
                    (clean, put_back),
                    (
                        Error::TooFewRevolutions { .. },
                        Error::TooFewRevolutions { .. }
                    )
                ),
                "{output:?}: {put_back:?}"
            );
        }
    }

    #[test]
    fn increment_input_checks_come_first() {
        for bad in [0, 1, 999] {
            let mut s = samples(1000);
            s[bad].gyro = f64::NAN;
            let e = run(s, GyroOutput::Increment).unwrap_err();
            assert_eq!(
                e,
                Error::NonFinite {
                    index: bad,
                    quantity: Quantity::Gyro
                }
            );
        }
        for bad in [1, 700] {
            let mut s = samples(1000);
            s[bad].time = s[bad - 1].time;
            let e = run(s, GyroOutput::Increment).unwrap_err();
            assert_eq!(e, Error::TimeNotIncreasing { index: bad });
        }
    }

    #[test]
    fn increment_mode_keeps_the_rows_whole_revolutions() {
        // 7200 rows of 0.05° are exactly one revolution, in either mode: the midpoints' arcs
        // tile [α_{−1}, α_{n−1}] as the rates' tile [α_0 − dα/2, α_{n−1} + dα/2].
        for revolutions in [1u32, 2] {
            let n = 7200 * revolutions as usize;
            for output in GyroOutput::ALL {
                let s = run(samples_of(n, output), output).unwrap();
                let d = &s.demodulation;
                assert_eq!(d.revolutions, revolutions, "{output:?}");
                assert_eq!(d.first_sample, 0, "{output:?}");
                assert_eq!(d.samples_used, n, "{output:?}");
            }
        }
        // One row short is not.
        for output in GyroOutput::ALL {
            let e = run(samples_of(7199, output), output).unwrap_err();
            match e {
                Error::TooFewRevolutions { revolutions, .. } => {
                    assert!((revolutions - 7199.0 / 7200.0).abs() < 1e-9, "{output:?}");
                }
                e => panic!("{output:?}: {e:?}"),
            }
        }
        // A single row gives no midpoint, and so no revolution.
        let e = run(samples_of(1, GyroOutput::Increment), GyroOutput::Increment).unwrap_err();
        assert!(matches!(e, Error::TooFewRevolutions { .. }), "{e:?}");
    }
}
