//! The one table of scenario keys: for each key its dotted path (as `--set` and `sweep --param`
//! spell it), data-sheet unit, default, range, label, group, whether it is an error term (and
//! which group of the error budget it belongs to), what it means, and how to reach it in a
//! [`Scenario`].
//!
//! Everything else that needs to know the keys derives from [`KEYS`] (and the few rules between
//! keys, [`RULES`]): the range checks ([`Scenario::check`]), sweeps' key lookup
//! ([`crate::study::sweep`]), the error budget's "errors off" scenario and its groups of
//! deterministic errors ([`crate::study::budget`]), the report's scenario table and the sweep's
//! axis labels (the CLI), and the key table of `scenarios/README.md`, which is generated from this
//! one (a test fails when the committed file is out of date, and rewrites it with
//! `NORTHFINDER_BLESS=1`: see `tests/readme.rs`).
//!
//! A key inside an entry of a list of tables (`[[base.motion]]`) has `N` for the entry's index in
//! its path: `base.motion.N.frequency_hz` is spelled `base.motion.0.frequency_hz` for the first
//! entry, and its refusals name the entry the same way.
//!
//! Adding a key: a field in its struct (with its serde default, in `mod.rs`), a row here, and
//! the code that simulates it.

use northfinder_core::sensor::MAGIC_SKEW;
use northfinder_core::solve::{MAX_HEIGHT, MIN_HEIGHT};
use northfinder_core::units::DEG;
use northfinder_solve::GyroOutput;

use super::{Scenario, MAX_SAMPLES};
use crate::instrument::base::Axis;

/// One key of a scenario file.
#[derive(Clone, Copy, Debug)]
pub struct Key {
    /// The dotted path, as `--set` and `sweep --param` spell it (`gyro.skew_deg`); a list
    /// entry's key has `N` in the place of the entry's index (`base.motion.N.frequency_hz`).
    pub path: &'static str,
    /// The data-sheet unit (`°/√h`); empty for a count, a switch or a word.
    pub unit: &'static str,
    /// The value a file that leaves the key out gets; `None` where the key is required (in its
    /// table: a key of an optional table or of a list entry is required only when that table or
    /// entry is written).
    pub default: Option<Value>,
    /// The range a numeric key must be in (every value must also be finite); `None` for the
    /// others. Rules that tie the key to another are in [`RULES`].
    pub range: Option<Range>,
    /// A short human label: the report's parameter name, a plot's axis label.
    pub label: &'static str,
    /// Whether the key is an error term: set to its default (a list entry's key: the list
    /// emptied) when errors are off ([`errors_off`]).
    pub error: bool,
    /// The group of deterministic errors the error budget copies the key with, to take that
    /// group's effect alone ([`BudgetGroup`]); a parameter of an error that [`errors_off`] keeps
    /// (a ripple's phase) may be in the group too, where copying it changes nothing.
    pub budget: Option<BudgetGroup>,
    /// What the key means (Markdown: the README's "meaning" column).
    pub doc: &'static str,
    /// The simulator's module that simulates it (the README's last column), empty if none.
    pub module: &'static str,
    access: Access,
}

/// A key's value, of the key's own kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A real number in the key's unit.
    Number(f64),
    /// A whole number.
    Whole(u32),
    /// A switch.
    Flag(bool),
    /// One of a few words (`gyro.output`: `rate` or `increments`).
    Word(&'static str),
}

impl Value {
    /// The value as a number, for a numeric key.
    pub fn number(self) -> Option<f64> {
        match self {
            Value::Number(x) => Some(x),
            Value::Whole(n) => Some(f64::from(n)),
            Value::Flag(_) | Value::Word(_) => None,
        }
    }

    /// The value as TOML writes it (`72.0`, `22`, `true`, `"rate"`).
    pub fn toml(self) -> String {
        match self {
            Value::Number(x) => format!("{x:?}"),
            Value::Whole(n) => n.to_string(),
            Value::Flag(b) => b.to_string(),
            Value::Word(w) => format!("\"{w}\""),
        }
    }
}

/// What kind of value a key holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number.
    Number,
    /// A whole number.
    Whole,
    /// A switch.
    Flag,
    /// One of these words.
    Word(&'static [&'static str]),
}

impl Kind {
    /// Whether a sweep can step it.
    pub fn is_numeric(self) -> bool {
        matches!(self, Kind::Number | Kind::Whole)
    }

    /// TOML's name for the type (`float`, `integer`, `boolean`, `string`).
    pub fn toml_type(self) -> &'static str {
        match self {
            Kind::Number => "float",
            Kind::Whole => "integer",
            Kind::Flag => "boolean",
            Kind::Word(_) => "string",
        }
    }
}

/// What zero does in a range, beside the interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Zero {
    /// As the interval says.
    AsInterval,
    /// Allowed as well (`encoder.bits`: 0, ideal, or 8…32).
    Allowed,
    /// Refused (`platform.rate_deg_s`: the platform must spin).
    Refused,
}

/// The range of a numeric key: an interval, each end in or out, with zero perhaps allowed or
/// refused beside it; every value must be finite. `rule` is the message's rule when a value is
/// outside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The lower end.
    pub lo: f64,
    /// Whether `lo` itself is in.
    pub lo_in: bool,
    /// The upper end (`f64::INFINITY`: none but finiteness, or a rule in [`RULES`]).
    pub hi: f64,
    /// Whether `hi` itself is in.
    pub hi_in: bool,
    /// What zero does.
    pub zero: Zero,
    /// The rule a value outside breaks, as refusals state it.
    pub rule: &'static str,
}

impl Range {
    /// `[lo, hi]`.
    const fn closed(lo: f64, hi: f64, rule: &'static str) -> Self {
        Range {
            lo,
            lo_in: true,
            hi,
            hi_in: true,
            zero: Zero::AsInterval,
            rule,
        }
    }

    /// `(lo, hi]`.
    const fn above(lo: f64, hi: f64, rule: &'static str) -> Self {
        Range {
            lo_in: false,
            ..Range::closed(lo, hi, rule)
        }
    }

    /// `[lo, hi)`.
    const fn below(lo: f64, hi: f64, rule: &'static str) -> Self {
        Range {
            hi_in: false,
            ..Range::closed(lo, hi, rule)
        }
    }

    /// The same with zero also allowed or refused.
    const fn zero(self, zero: Zero) -> Self {
        Range { zero, ..self }
    }

    /// Whether `x` is in the range.
    pub fn contains(&self, x: f64) -> bool {
        if !x.is_finite() {
            return false;
        }
        match self.zero {
            Zero::Allowed if x == 0.0 => return true,
            Zero::Refused if x == 0.0 => return false,
            _ => {}
        }
        let above = if self.lo_in {
            x >= self.lo
        } else {
            x > self.lo
        };
        let below = if self.hi_in {
            x <= self.hi
        } else {
            x < self.hi
        };
        above && below
    }
}

/// A rule that ties a key to another, checked once every key is in its own range: refused as
/// `key` = `value` breaking `rule`. A rule on a list entry's key is checked for each entry, the
/// `usize` of `value` and `holds` its index (ignored for the key of a table), and the refusal
/// names the entry (`base.vibration.0.high_hz`).
#[derive(Clone, Copy, Debug)]
pub struct Rule {
    /// The key the refusal names: a row of [`KEYS`] (`base.vibration.N.high_hz`).
    pub key: &'static str,
    /// The rule, as the refusal states it.
    pub rule: &'static str,
    /// The value the refusal shows.
    pub value: fn(&Scenario, usize) -> f64,
    /// Whether the scenario keeps the rule.
    pub holds: fn(&Scenario, usize) -> bool,
}

/// The part of the instrument (a scenario file's top-level table) a key belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// `[site]`.
    Site,
    /// `[vehicle]`.
    Vehicle,
    /// `[platform]` (and `[platform.index]`).
    Platform,
    /// `[sampling]`.
    Sampling,
    /// `[encoder]`.
    Encoder,
    /// `[gyro]`.
    Gyro,
    /// `[accelerometer]`.
    Accelerometer,
    /// `[base]` (its `[[base.motion]]` terms).
    Base,
    /// `[triad]`.
    Triad,
}

impl Group {
    /// Every group, in the file's order.
    pub const ALL: [Group; 9] = [
        Group::Site,
        Group::Vehicle,
        Group::Platform,
        Group::Sampling,
        Group::Encoder,
        Group::Gyro,
        Group::Accelerometer,
        Group::Base,
        Group::Triad,
    ];

    /// Its table's name (`gyro`).
    pub fn name(self) -> &'static str {
        match self {
            Group::Site => "site",
            Group::Vehicle => "vehicle",
            Group::Platform => "platform",
            Group::Sampling => "sampling",
            Group::Encoder => "encoder",
            Group::Gyro => "gyro",
            Group::Accelerometer => "accelerometer",
            Group::Base => "base",
            Group::Triad => "triad",
        }
    }

    /// Its title in a report (`Vehicle (the truth)`).
    pub fn title(self) -> &'static str {
        match self {
            Group::Site => "Site",
            Group::Vehicle => "Vehicle (the truth)",
            Group::Platform => "Platform",
            Group::Sampling => "Sampling",
            Group::Encoder => "Encoder",
            Group::Gyro => "Gyro",
            Group::Accelerometer => "Accelerometer",
            Group::Base => "Base motion",
            Group::Triad => "Triad",
        }
    }
}

/// A group of deterministic errors the error budget takes together: each is one noise-free
/// simulation with only that group's keys copied from the scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BudgetGroup {
    /// The gyro's skew, tilt and azimuth-offset errors.
    GyroInstallation,
    /// The accelerometer's skew, tilt and azimuth-offset errors.
    AccelInstallation,
    /// The platform's rate ripple at 1× and 2× the rotation frequency.
    HarmonicRipple,
    /// The encoder's eccentricity and resolution.
    Encoder,
    /// The gyro's scale factor, its asymmetry and the lock-in.
    GyroScaleLockIn,
    /// The gyro channel's delay.
    GyroDelay,
    /// The gyro's pulses (and the increments they need).
    GyroPulses,
    /// The accelerometer's scale factor, LSB and radius.
    AccelScaleLsbRadius,
    /// The vehicle's motion: `[[base.motion]]`, `[[base.sway]]`, `[[base.vibration]]`.
    BaseMotion,
}

impl BudgetGroup {
    /// Every group, in the budget's order.
    pub const ALL: [BudgetGroup; 9] = [
        BudgetGroup::GyroInstallation,
        BudgetGroup::AccelInstallation,
        BudgetGroup::HarmonicRipple,
        BudgetGroup::Encoder,
        BudgetGroup::GyroScaleLockIn,
        BudgetGroup::GyroDelay,
        BudgetGroup::GyroPulses,
        BudgetGroup::AccelScaleLsbRadius,
        BudgetGroup::BaseMotion,
    ];

    /// The budget term's name.
    pub fn name(self) -> &'static str {
        match self {
            BudgetGroup::GyroInstallation => "gyro installation (skew, tilt, offset)",
            BudgetGroup::AccelInstallation => "accelerometer installation (skew, tilt, offset)",
            BudgetGroup::HarmonicRipple => "harmonic rate ripple (1×, 2×)",
            BudgetGroup::Encoder => "encoder eccentricity and resolution",
            BudgetGroup::GyroScaleLockIn => "gyro scale factor and lock-in",
            BudgetGroup::GyroDelay => "gyro delay",
            BudgetGroup::GyroPulses => "gyro pulse quantization (undithered)",
            BudgetGroup::AccelScaleLsbRadius => "accelerometer scale, LSB, radius",
            BudgetGroup::BaseMotion => "base sway and vibration",
        }
    }

    /// Copies this group's keys from `from` into `to`.
    pub fn copy(self, to: &mut Scenario, from: &Scenario) {
        if self == BudgetGroup::BaseMotion {
            // Lists of tables: their entries, not keys of entries an error-free scenario lacks.
            to.base = from.base.clone();
            return;
        }
        for key in KEYS.iter().filter(|k| k.budget == Some(self)) {
            for entry in 0..key.entries(from) {
                if let Some(v) = key.get(from, entry) {
                    key.set(to, entry, v);
                }
            }
        }
    }
}

/// A list of tables (`[[base.motion]]`): its keys are the rows whose [`Key::list`] it is.
#[derive(Debug)]
pub struct List {
    /// Its dotted path (`base.motion`).
    pub path: &'static str,
    /// What the entries are, together (a report's row when there are none).
    pub label: &'static str,
    /// What no entries mean.
    pub empty: &'static str,
    /// What one entry is called (`term`).
    pub entry: &'static str,
    len: fn(&Scenario) -> usize,
    clear: fn(&mut Scenario),
}

impl List {
    /// The number of entries in `s`.
    pub fn len(&self, s: &Scenario) -> usize {
        (self.len)(s)
    }

    /// Whether `s` has no entries.
    pub fn is_empty(&self, s: &Scenario) -> bool {
        self.len(s) == 0
    }

    /// The keys of an entry, in the table's order.
    pub fn keys(&'static self) -> impl Iterator<Item = &'static Key> {
        KEYS.iter()
            .filter(move |k| k.list().is_some_and(|l| std::ptr::eq(l, self)))
    }
}

/// `[[base.motion]]`: the vehicle's sway and vibration, one table a term.
pub static MOTION: List = List {
    path: "base.motion",
    label: "sway and vibration",
    empty: "none (a still vehicle)",
    entry: "term",
    len: |s| s.base.motion.len(),
    clear: |s| s.base.motion.clear(),
};

/// `[[base.sway]]`: the vehicle's narrowband random sway, one table a resonance.
pub static SWAY: List = List {
    path: "base.sway",
    label: "random sway",
    empty: "none",
    entry: "sway",
    len: |s| s.base.sway.len(),
    clear: |s| s.base.sway.clear(),
};

/// `[[base.vibration]]`: the vehicle's broadband random vibration, one table a band.
pub static VIBRATION: List = List {
    path: "base.vibration",
    label: "random vibration",
    empty: "none",
    entry: "vibration",
    len: |s| s.base.vibration.len(),
    clear: |s| s.base.vibration.clear(),
};

/// Every list of tables.
pub static LISTS: [&List; 3] = [&MOTION, &SWAY, &VIBRATION];

/// Where a value of type `T` is in a scenario; the `usize` is a list entry's index (ignored for
/// the key of a table).
#[derive(Clone, Copy)]
struct Field<T: 'static> {
    get: fn(&Scenario, usize) -> Option<&T>,
    get_mut: fn(&mut Scenario, usize) -> Option<&mut T>,
}

/// How a key's value is reached, by its kind.
#[derive(Clone, Copy)]
enum Access {
    Number(Field<f64>),
    Whole(Field<u32>),
    Flag(Field<bool>),
    Word {
        words: &'static [&'static str],
        get: fn(&Scenario, usize) -> Option<&'static str>,
        set: fn(&mut Scenario, usize, &str) -> bool,
    },
}

impl std::fmt::Debug for Access {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Access::Number(_) => "Number",
            Access::Whole(_) => "Whole",
            Access::Flag(_) => "Flag",
            Access::Word { .. } => "Word",
        })
    }
}

impl Key {
    /// What kind of value it holds.
    pub fn kind(&self) -> Kind {
        match self.access {
            Access::Number(_) => Kind::Number,
            Access::Whole(_) => Kind::Whole,
            Access::Flag(_) => Kind::Flag,
            Access::Word { words, .. } => Kind::Word(words),
        }
    }

    /// The list of tables whose entries hold it, if any.
    pub fn list(&self) -> Option<&'static List> {
        LISTS.iter().copied().find(|l| {
            self.path
                .strip_prefix(l.path)
                .is_some_and(|r| r.starts_with(".N."))
        })
    }

    /// The part of the instrument it belongs to: its path's first table.
    pub fn group(&self) -> Group {
        let first = self.path.split('.').next().unwrap_or_default();
        Group::ALL
            .into_iter()
            .find(|g| g.name() == first)
            .expect("every key's path starts with its group's table")
    }

    /// The table that holds it (`platform.index`; `base.motion.N` for a list entry's key).
    pub fn table(&self) -> &'static str {
        self.path.rsplit_once('.').map_or("", |(t, _)| t)
    }

    /// Its name in its table (`dwell_s`).
    pub fn name(&self) -> &'static str {
        self.path.rsplit_once('.').map_or(self.path, |(_, k)| k)
    }

    /// Its path for list entry `entry` (`base.motion.2.frequency_hz`); the path itself for the
    /// key of a table.
    pub fn spelled(&self, entry: usize) -> String {
        match self.list() {
            Some(list) => format!("{}.{entry}.{}", list.path, self.name()),
            None => self.path.to_owned(),
        }
    }

    /// How many places `s` has for it: its list's entries, or 1 (whether or not an optional
    /// table holding it is there: [`Key::get`] says).
    pub fn entries(&self, s: &Scenario) -> usize {
        self.list().map_or(1, |l| l.len(s))
    }

    /// Its value in `s` (for a list entry's key, in entry `entry`); `None` where `s` has no place
    /// for it (an optional table or an entry it leaves out).
    pub fn get(&self, s: &Scenario, entry: usize) -> Option<Value> {
        match self.access {
            Access::Number(f) => (f.get)(s, entry).map(|x| Value::Number(*x)),
            Access::Whole(f) => (f.get)(s, entry).map(|n| Value::Whole(*n)),
            Access::Flag(f) => (f.get)(s, entry).map(|b| Value::Flag(*b)),
            Access::Word { get, .. } => get(s, entry).map(Value::Word),
        }
    }

    /// Its value in `s` as a number, for a numeric key.
    pub fn number(&self, s: &Scenario, entry: usize) -> Option<f64> {
        self.get(s, entry).and_then(Value::number)
    }

    /// Sets it in `s` to `value`; false (and `s` unchanged) where `s` has no place for it or the
    /// value is not of the key's kind (a word it does not know).
    pub fn set(&self, s: &mut Scenario, entry: usize, value: Value) -> bool {
        fn put<T>(place: Option<&mut T>, value: T) -> bool {
            place.map(|p| *p = value).is_some()
        }
        match (self.access, value) {
            (Access::Number(f), Value::Number(x)) => put((f.get_mut)(s, entry), x),
            (Access::Whole(f), Value::Whole(n)) => put((f.get_mut)(s, entry), n),
            (Access::Flag(f), Value::Flag(b)) => put((f.get_mut)(s, entry), b),
            (Access::Word { set, .. }, Value::Word(w)) => set(s, entry, w),
            _ => false,
        }
    }

    /// A row with only its path and access; the builders below add the rest.
    const fn at(path: &'static str, access: Access) -> Self {
        Key {
            path,
            unit: "",
            default: None,
            range: None,
            label: "",
            error: false,
            budget: None,
            doc: "",
            module: "",
            access,
        }
    }

    const fn unit(self, unit: &'static str) -> Self {
        Key { unit, ..self }
    }

    const fn label(self, label: &'static str) -> Self {
        Key { label, ..self }
    }

    /// Optional, with this default.
    const fn or(self, default: Value) -> Self {
        Key {
            default: Some(default),
            ..self
        }
    }

    const fn range(self, range: Range) -> Self {
        Key {
            range: Some(range),
            ..self
        }
    }

    /// An error term.
    const fn error(self) -> Self {
        Key {
            error: true,
            ..self
        }
    }

    const fn budget(self, group: BudgetGroup) -> Self {
        Key {
            budget: Some(group),
            ..self
        }
    }

    const fn doc(self, doc: &'static str) -> Self {
        Key { doc, ..self }
    }

    const fn module(self, module: &'static str) -> Self {
        Key { module, ..self }
    }
}

/// The key whose path is `path`, with the list entry it names (0 for the key of a table):
/// `base.motion.2.frequency_hz` is row `base.motion.N.frequency_hz`, entry 2.
pub fn find(path: &str) -> Option<(&'static Key, usize)> {
    KEYS.iter().find_map(|key| match key.list() {
        None => (key.path == path).then_some((key, 0)),
        Some(list) => {
            let rest = path.strip_prefix(list.path)?.strip_prefix('.')?;
            let (index, name) = rest.split_once('.')?;
            let entry = index
                .parse()
                .ok()
                .filter(|_| index.bytes().all(|b| b.is_ascii_digit()))?;
            (name == key.name()).then_some((key, entry))
        }
    })
}

/// Every error off: each error term ([`Key::error`](Key#structfield.error)) at its default, the lists of error terms
/// emptied. The instrument, the truth and the constant drift and bias (which do not move the
/// heading) are kept.
pub fn errors_off(s: &mut Scenario) {
    for key in KEYS.iter().filter(|k| k.error) {
        match (key.list(), key.default) {
            (Some(list), _) => (list.clear)(s),
            (None, Some(default)) => {
                key.set(s, 0, default);
            }
            (None, None) => unreachable!("an error term has a default: `{}`", key.path),
        }
    }
}

/// A table's number: `at!(Number, gyro.skew_deg)`.
macro_rules! at {
    ($kind:ident, $table:ident . $key:ident) => {
        Key::at(
            concat!(stringify!($table), ".", stringify!($key)),
            Access::$kind(Field {
                get: |s, _| Some(&s.$table.$key),
                get_mut: |s, _| Some(&mut s.$table.$key),
            }),
        )
    };
}

/// A number of the optional `[platform.index]`.
macro_rules! index {
    ($kind:ident, $key:ident) => {
        Key::at(
            concat!("platform.index.", stringify!($key)),
            Access::$kind(Field {
                get: |s, _| s.platform.index.as_ref().map(|i| &i.$key),
                get_mut: |s, _| s.platform.index.as_mut().map(|i| &mut i.$key),
            }),
        )
    };
}

/// A number of a `[[base.motion]]` entry (`[[base.sway]]`'s with `motion!(sway, …)`).
macro_rules! motion {
    ($kind:ident, $key:ident) => {
        motion!(motion, $kind, $key)
    };
    ($list:ident, $kind:ident, $key:ident) => {
        Key::at(
            concat!("base.", stringify!($list), ".N.", stringify!($key)),
            Access::$kind(Field {
                get: |s, i| s.base.$list.get(i).map(|m| &m.$key),
                get_mut: |s, i| s.base.$list.get_mut(i).map(|m| &mut m.$key),
            }),
        )
    };
}

/// A `[[base.motion]]`-like entry's `axis` (`axis!(sway)` for `base.sway.N.axis`).
macro_rules! axis {
    ($list:ident) => {
        Key::at(
            concat!("base.", stringify!($list), ".N.axis"),
            Access::Word {
                words: AXES,
                get: |s, i| s.base.$list.get(i).map(|m| axis_word(m.axis)),
                set: |s, i, w| match (s.base.$list.get_mut(i), axis_of(w)) {
                    (Some(m), Some(axis)) => {
                        m.axis = axis;
                        true
                    }
                    _ => false,
                },
            },
        )
        .label("axis")
        .error()
        .module("base")
    };
}

const ZERO: Value = Value::Number(0.0);
const FINITE: Range = Range::closed(-1e6, 1e6, "must be a finite number");
const PHASE: Range = Range::closed(-1e6, 1e6, "a phase must be a finite angle");
const NOISE: Range = Range::closed(0.0, 1e6, "noise must be zero or positive");
const SKEW: Range = Range::above(0.0, 90.0, "skew must be in (0°, 90°]");
const RIPPLE: Range = Range::closed(0.0, 0.1, "relative ripple must be within 0…0.1");
const ENCODER: Range = Range::closed(0.0, 3600.0, "must be within 0…3600″");
/// An encoder noisier than 0.1° is no angle measurement for a north finder: the finder takes
/// the spin's direction once the encoder has turned 1° one way and refuses a turn back by 2°
/// (northfinder_core::sample), ten and twenty of this σ.
const ENCODER_NOISE: Range = Range::closed(
    0.0,
    360.0,
    "encoder noise must be within 0…360″ (0.1°, a tenth of what the finder needs to see the spin's direction)",
);
const SCALE: Range = Range::closed(-1e5, 1e5, "scale-factor error must be within ±10⁵ ppm");
const INSTALLATION: Range = Range::closed(
    -36_000.0,
    36_000.0,
    "installation errors must be within ±10°",
);

const DURATION: &str = "duration must be positive and the record at most 10⁸ samples";
const SPIN_UP: &str = "the spin-up must be zero or positive and shorter than the record";
const JITTER: &str = "jitter must be within 0…0.1 of the sample interval";
const COUNT: &str =
    "the encoder's count must be finer than the platform's turn between two samples \
                     (2^bits > 360°·rate_hz/|rate_deg_s|): a coarser encoder repeats its readings, \
                     and its rounding, which then does not average out, biases the gyro drift";
const PULSES: &str =
    "the gyro's turn in a sample must hold at least 8 pulses \
                      (8·pulse_arcsec ≤ 3600·|rate_deg_s·cos skew_deg|/rate_hz): coarser pulses are \
                      not told from a logger's spikes (northfinder_solve::checks::screen::FINE)";
const RMS: Range = Range::closed(0.0, 36_000.0, "rms must be within 0…36000″");
const BAND: Range = Range::above(0.0, 1e4, "band edges must be in (0, 10000] Hz");
const NYQUIST: &str =
    "the frequency must be at most the Nyquist frequency, `sampling.rate_hz`/2 (faster motion \
     would alias in the record)";
const DELAY: &str = "delay must be within 0…one sample interval";
const TRUE_SKEW: &str = "the true skew must stay in (0°, 90°]";

/// `gyro.output`'s words, as the file spells them.
const OUTPUTS: &[&str] = &["rate", "increments"];

/// `[[base.motion]]`'s axes, as the file spells them.
const AXES: &[&str] = &["yaw", "pitch", "roll"];

/// The word for a gyro output (`rate`, `increments`).
pub fn output_word(output: GyroOutput) -> &'static str {
    match output {
        GyroOutput::Rate => OUTPUTS[0],
        GyroOutput::Increment => OUTPUTS[1],
    }
}

/// The gyro output a word names.
pub fn output_of(word: &str) -> Option<GyroOutput> {
    GyroOutput::ALL
        .into_iter()
        .find(|o| output_word(*o) == word)
}

fn axis_word(axis: Axis) -> &'static str {
    match axis {
        Axis::Yaw => AXES[0],
        Axis::Pitch => AXES[1],
        Axis::Roll => AXES[2],
    }
}

fn axis_of(word: &str) -> Option<Axis> {
    [Axis::Yaw, Axis::Pitch, Axis::Roll]
        .into_iter()
        .find(|a| axis_word(*a) == word)
}

/// Every key, table by table in the file's order.
pub static KEYS: &[Key] = &[
    // [site]
    at!(Number, site.latitude_deg)
        .unit("°")
        .label("latitude")
        .range(Range::closed(
            -89.0,
            89.0,
            "north finding needs |latitude| ≤ 89°",
        ))
        .doc("geodetic latitude, north positive"),
    at!(Number, site.height_m)
        .unit("m")
        .label("height")
        .or(ZERO)
        .range(Range::closed(
            MIN_HEIGHT,
            MAX_HEIGHT,
            "height must be within −1000…20000 m",
        ))
        .doc("above the WGS84 ellipsoid; sets the normal gravity"),
    // [vehicle]
    at!(Number, vehicle.azimuth_deg)
        .unit("°")
        .label("azimuth")
        .range(Range::below(0.0, 360.0, "azimuth must be in [0, 360)"))
        .doc("true azimuth of the body's forward axis, clockwise from north"),
    at!(Number, vehicle.pitch_deg)
        .unit("°")
        .label("pitch")
        .range(Range::closed(-30.0, 30.0, "pitch must be within ±30°"))
        .doc("nose up positive"),
    at!(Number, vehicle.roll_deg)
        .unit("°")
        .label("roll")
        .range(Range::closed(-30.0, 30.0, "roll must be within ±30°"))
        .doc("right side down positive"),
    // [platform]
    at!(Number, platform.rate_deg_s)
        .unit("°/s")
        .label("spin rate")
        .range(
            Range::closed(
                -360.0,
                360.0,
                "the platform must spin: 0 < |rate| ≤ 360 °/s",
            )
            .zero(Zero::Refused),
        )
        .doc("spin rate, counter-clockwise seen from above positive"),
    at!(Number, platform.start_deg)
        .unit("°")
        .label("start angle")
        .or(ZERO)
        .range(Range::closed(
            -1e6,
            1e6,
            "start angle must be a finite angle",
        ))
        .doc("platform angle at the first sample"),
    at!(Number, platform.spin_up_s)
        .unit("s")
        .label("spin-up")
        .or(ZERO)
        .range(Range::closed(0.0, f64::INFINITY, SPIN_UP))
        .error()
        .doc(
            "linear ramp from rest to `rate_deg_s` at the start of the record, shorter than the \
             record; `solve` finds the steady part itself",
        )
        .module("platform"),
    at!(Number, platform.ripple_1x)
        .unit("relative")
        .label("rate ripple 1×")
        .or(ZERO)
        .range(RIPPLE)
        .error()
        .budget(BudgetGroup::HarmonicRipple)
        .doc("rate ripple at the rotation frequency, relative amplitude: δα̇ = ω·a·sin(|ω|t + p)")
        .module("platform"),
    at!(Number, platform.ripple_1x_phase_deg)
        .unit("°")
        .label("rate ripple 1× phase")
        .or(ZERO)
        .range(PHASE)
        .budget(BudgetGroup::HarmonicRipple)
        .doc("its phase p")
        .module("platform"),
    at!(Number, platform.ripple_2x)
        .unit("relative")
        .label("rate ripple 2×")
        .or(ZERO)
        .range(RIPPLE)
        .error()
        .budget(BudgetGroup::HarmonicRipple)
        .doc("the same at twice the rotation frequency")
        .module("platform"),
    at!(Number, platform.ripple_2x_phase_deg)
        .unit("°")
        .label("rate ripple 2× phase")
        .or(ZERO)
        .range(PHASE)
        .budget(BudgetGroup::HarmonicRipple)
        .doc("its phase")
        .module("platform"),
    at!(Number, platform.ripple_random)
        .unit("relative")
        .label("random rate ripple, 1σ")
        .or(ZERO)
        .range(RIPPLE)
        .error()
        .doc("random rate ripple, relative 1σ, band-limited white (16 random tones a trial)")
        .module("platform"),
    at!(Number, platform.ripple_bandwidth_hz)
        .unit("Hz")
        .label("random ripple bandwidth")
        .or(Value::Number(1.0))
        .range(Range::above(0.0, 1e4, "bandwidth must be in (0, 10000] Hz"))
        .doc("its bandwidth")
        .module("platform"),
    // [platform.index]
    index!(Whole, positions)
        .label("positions")
        .range(Range::closed(
            2.0,
            360.0,
            "an index table needs 2…360 positions",
        ))
        .doc(
            "index and dwell instead of spinning (the static baselines; leave the table out to \
             spin): N equally spaced positions from `start_deg`; the sign of `rate_deg_s` sets \
             the direction of the moves",
        )
        .module("platform"),
    index!(Number, dwell_s)
        .unit("s")
        .label("dwell")
        .range(Range::above(0.0, 1e6, "dwell must be positive"))
        .doc("rest at each position")
        .module("platform"),
    index!(Number, move_s)
        .unit("s")
        .label("move")
        .range(Range::above(0.0, 1e6, "move time must be positive"))
        .doc("each move, cosine velocity profile")
        .module("platform"),
    index!(Number, ringing_arcsec)
        .unit("″")
        .label("ringing amplitude")
        .or(ZERO)
        .range(Range::closed(0.0, 3600.0, "ringing must be within 0…3600″"))
        .doc("settling: after each move the platform rings, a·e^(−t/τ)·sin(2πft)")
        .module("platform"),
    index!(Number, ringing_tau_s)
        .unit("s")
        .label("ringing time constant")
        .or(Value::Number(0.1))
        .range(Range::above(
            0.0,
            1e3,
            "ringing time constant must be positive",
        ))
        .doc("its decay time constant τ")
        .module("platform"),
    index!(Number, ringing_hz)
        .unit("Hz")
        .label("ringing frequency")
        .or(Value::Number(5.0))
        .range(Range::above(0.0, 1e3, "ringing frequency must be positive"))
        .doc("its frequency f")
        .module("platform"),
    // [sampling]
    at!(Number, sampling.rate_hz)
        .unit("Hz")
        .label("sample rate")
        .range(Range::above(
            0.0,
            1e5,
            "sample rate must be in (0, 100000] Hz",
        ))
        .doc("samples per second"),
    at!(Number, sampling.duration_s)
        .unit("s")
        .label("duration")
        .range(Range::above(0.0, f64::INFINITY, DURATION))
        .doc("record length; the record has round(rate_hz × duration_s) samples"),
    at!(Number, sampling.jitter_s)
        .unit("s")
        .label("jitter")
        .or(ZERO)
        .range(Range::closed(0.0, f64::INFINITY, JITTER))
        .error()
        .doc(
            "1σ of the true sampling instant about the row's nominal time, common to all \
             channels",
        )
        .module("simulate"),
    // [encoder]
    at!(Flag, encoder.wrapped)
        .label("wrapped")
        .or(Value::Flag(true))
        .doc("the encoder column wrapped to [0, 2π) (true) or unwrapped (false)"),
    at!(Whole, encoder.bits)
        .unit("bits")
        .label("resolution")
        .or(Value::Whole(0))
        .range(
            Range::closed(8.0, 32.0, "resolution must be 0 (ideal) or 8…32 bits")
                .zero(Zero::Allowed),
        )
        .error()
        .budget(BudgetGroup::Encoder)
        .doc("resolution per revolution, rounded to the nearest count; 0 = ideal")
        .module("encoder"),
    at!(Number, encoder.eccentricity_arcsec)
        .unit("″")
        .label("eccentricity")
        .or(ZERO)
        .range(ENCODER)
        .error()
        .budget(BudgetGroup::Encoder)
        .doc("once-per-revolution error e·sin(α + p)")
        .module("encoder"),
    at!(Number, encoder.eccentricity_phase_deg)
        .unit("°")
        .label("eccentricity phase")
        .or(ZERO)
        .range(PHASE)
        .error()
        .budget(BudgetGroup::Encoder)
        .doc("its phase p")
        .module("encoder"),
    at!(Number, encoder.noise_arcsec)
        .unit("″")
        .label("noise")
        .or(ZERO)
        .range(ENCODER_NOISE)
        .error()
        .doc("white random error, 1σ per reading")
        .module("encoder"),
    // [gyro]
    at!(Number, gyro.skew_deg)
        .unit("°")
        .label("skew")
        .or(Value::Number(MAGIC_SKEW / DEG))
        .range(SKEW)
        .doc("angle of the sensitive axis from the spin axis (default arccos 1/√3)"),
    at!(Number, gyro.azimuth_offset_deg)
        .unit("°")
        .label("azimuth offset")
        .or(ZERO)
        .range(FINITE)
        .doc("azimuth of the axis on the platform, counter-clockwise from platform zero"),
    at!(Number, gyro.constant_drift_deg_h)
        .unit("°/h")
        .label("constant drift")
        .or(ZERO)
        .range(FINITE)
        .doc("constant drift"),
    at!(Number, gyro.white_noise_deg_h)
        .unit("°/h")
        .label("white noise, 1σ per sample")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc("white random drift, 1σ **per sample** (so N = σ/√f_s)")
        .module("simulate"),
    at!(Number, gyro.angle_random_walk_deg_rt_h)
        .unit("°/√h")
        .label("angle random walk")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc(
            "ARW N: white rate noise with Allan deviation N/√τ (a sample's σ is N·√f_s; adds \
             to `white_noise_deg_h` in quadrature)",
        )
        .module("process"),
    at!(Number, gyro.bias_instability_deg_h)
        .unit("°/h")
        .label("bias instability")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc(
            "the flicker floor of the Allan deviation (the data-sheet number, = 0.664 × the \
             IEEE coefficient B), realised as a sum of Gauss–Markov processes flat over \
             1…1000 s",
        )
        .module("process"),
    at!(Number, gyro.rate_random_walk_deg_h_rt_h)
        .unit("°/h/√h")
        .label("rate random walk")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc("RRW K: Allan deviation K·√(τ/3)")
        .module("process"),
    at!(Number, gyro.markov_sigma_deg_h)
        .unit("°/h")
        .label("Gauss–Markov drift, 1σ")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc("first-order Gauss–Markov drift, 1σ")
        .module("process"),
    at!(Number, gyro.markov_tau_s)
        .unit("s")
        .label("Gauss–Markov correlation time")
        .or(Value::Number(100.0))
        .range(Range::above(
            0.0,
            1e7,
            "correlation time must be in (0, 10⁷] s",
        ))
        .error()
        .doc("its correlation time")
        .module("process"),
    at!(Number, gyro.scale_factor_ppm)
        .unit("ppm")
        .label("scale factor")
        .or(ZERO)
        .range(SCALE)
        .error()
        .budget(BudgetGroup::GyroScaleLockIn)
        .doc("scale-factor error k")
        .module("rlg"),
    at!(Number, gyro.scale_factor_asymmetry_ppm)
        .unit("ppm")
        .label("scale factor asymmetry")
        .or(ZERO)
        .range(SCALE)
        .error()
        .budget(BudgetGroup::GyroScaleLockIn)
        .doc("asymmetry κ: the scale factor is 1 + k ± κ/2 for positive / negative input")
        .module("rlg"),
    at!(Number, gyro.skew_error_arcsec)
        .unit("″")
        .label("skew error")
        .or(ZERO)
        .range(INSTALLATION)
        .error()
        .budget(BudgetGroup::GyroInstallation)
        .doc("true skew − nominal skew (the solver is given the nominal)")
        .module("simulate::installed"),
    at!(Number, gyro.tilt_error_arcsec)
        .unit("″")
        .label("tilt error")
        .or(ZERO)
        .range(INSTALLATION)
        .error()
        .budget(BudgetGroup::GyroInstallation)
        .doc("tilt of the axis out of its plane, towards increasing platform angle")
        .module("simulate::installed"),
    at!(Number, gyro.azimuth_offset_error_arcsec)
        .unit("″")
        .label("azimuth offset error")
        .or(ZERO)
        .range(INSTALLATION)
        .error()
        .budget(BudgetGroup::GyroInstallation)
        .doc(
            "true azimuth offset − `azimuth_offset_deg` (a calibration residual; the solver is \
             told the nominal)",
        )
        .module("simulate::installed"),
    at!(Number, gyro.lock_in_deg_s)
        .unit("°/s")
        .label("lock-in threshold")
        .or(ZERO)
        .range(Range::closed(0.0, 10.0, "lock-in must be within 0…10 °/s"))
        .error()
        .budget(BudgetGroup::GyroScaleLockIn)
        .doc("lock-in threshold Ω_L: output 0 for |ω| < Ω_L, sign(ω)·√(ω² − Ω_L²) outside")
        .module("rlg"),
    Key::at(
        "gyro.output",
        Access::Word {
            words: OUTPUTS,
            get: |s, _| Some(output_word(s.gyro.output)),
            set: |s, _, w| output_of(w).map(|o| s.gyro.output = o).is_some(),
        },
    )
    .label("output")
    .or(Value::Word("rate"))
    .error()
    .budget(BudgetGroup::GyroPulses)
    .doc(
        "`\"rate\"` (column `gyro_rad_s`) or `\"increments\"` (column `gyro_dtheta_rad`, the \
         angle over the interval ending at the row's time)",
    )
    .module("rlg"),
    at!(Number, gyro.pulse_arcsec)
        .unit("″")
        .label("pulse weight")
        .or(ZERO)
        .range(Range::closed(
            0.0,
            2.0,
            "pulse weight must be within 0…2″ (coarser undithered pulses carry a patterned \
             error the σ does not hold: northfinder_solve::checks::physics::PULSE_WARN)",
        ))
        .error()
        .budget(BudgetGroup::GyroPulses)
        .doc(
            "pulse weight of the increments (needs `output = \"increments\"`); the counter \
             carries the remainder",
        )
        .module("rlg"),
    at!(Number, gyro.delay_s)
        .unit("s")
        .label("delay")
        .or(ZERO)
        .range(Range::closed(0.0, f64::INFINITY, DELAY))
        .error()
        .budget(BudgetGroup::GyroDelay)
        .doc("delay of the gyro channel behind the encoder")
        .module("simulate"),
    // [accelerometer]
    at!(Number, accelerometer.skew_deg)
        .unit("°")
        .label("skew")
        .or(Value::Number(MAGIC_SKEW / DEG))
        .range(SKEW)
        .doc("as for the gyro"),
    at!(Number, accelerometer.azimuth_offset_deg)
        .unit("°")
        .label("azimuth offset")
        .or(ZERO)
        .range(FINITE)
        .doc("as for the gyro"),
    at!(Number, accelerometer.constant_bias_ug)
        .unit("µg")
        .label("constant bias")
        .or(ZERO)
        .range(FINITE)
        .doc("constant bias (1 µg = 9.80665 × 10⁻⁶ m/s²)"),
    at!(Number, accelerometer.white_noise_ug)
        .unit("µg")
        .label("white noise, 1σ per sample")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc("white noise, 1σ per sample")
        .module("simulate"),
    at!(Number, accelerometer.velocity_random_walk_ug_rt_hz)
        .unit("µg/√Hz")
        .label("velocity random walk")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc(
            "VRW: white noise with Allan deviation N/√τ (a sample's σ is N·√f_s; adds to \
             `white_noise_ug` in quadrature)",
        )
        .module("process"),
    at!(Number, accelerometer.bias_instability_ug)
        .unit("µg")
        .label("bias instability")
        .or(ZERO)
        .range(NOISE)
        .error()
        .doc("flicker floor of the Allan deviation, as for the gyro")
        .module("process"),
    at!(Number, accelerometer.scale_factor_ppm)
        .unit("ppm")
        .label("scale factor")
        .or(ZERO)
        .range(SCALE)
        .error()
        .budget(BudgetGroup::AccelScaleLsbRadius)
        .doc("scale-factor error")
        .module("pendulous"),
    at!(Number, accelerometer.lsb_ug)
        .unit("µg")
        .label("LSB")
        .or(ZERO)
        .range(Range::closed(0.0, 1e4, "LSB must be within 0…10⁴ µg"))
        .error()
        .budget(BudgetGroup::AccelScaleLsbRadius)
        .doc("quantization step, rounded to the nearest")
        .module("pendulous"),
    at!(Number, accelerometer.skew_error_arcsec)
        .unit("″")
        .label("skew error")
        .or(ZERO)
        .range(INSTALLATION)
        .error()
        .budget(BudgetGroup::AccelInstallation)
        .doc("as for the gyro")
        .module("simulate::installed"),
    at!(Number, accelerometer.tilt_error_arcsec)
        .unit("″")
        .label("tilt error")
        .or(ZERO)
        .range(INSTALLATION)
        .error()
        .budget(BudgetGroup::AccelInstallation)
        .doc("as for the gyro")
        .module("simulate::installed"),
    at!(Number, accelerometer.azimuth_offset_error_arcsec)
        .unit("″")
        .label("azimuth offset error")
        .or(ZERO)
        .range(INSTALLATION)
        .error()
        .budget(BudgetGroup::AccelInstallation)
        .doc("as for the gyro")
        .module("simulate::installed"),
    at!(Number, accelerometer.radius_mm)
        .unit("mm")
        .label("radius")
        .or(ZERO)
        .range(Range::closed(
            0.0,
            1000.0,
            "radius must be within 0…1000 mm",
        ))
        .error()
        .budget(BudgetGroup::AccelScaleLsbRadius)
        .doc(
            "proof mass off the rotation axis along the axis' horizontal direction: adds \
             −α̇²·r·sin β (centripetal)",
        )
        .module("simulate"),
    // [[base.motion]]
    axis!(motion).doc(
        "`\"yaw\"` (the azimuth), `\"pitch\"` or `\"roll\"`; a sinusoidal term, one \
         `[[base.motion]]` table a term",
    ),
    motion!(Number, amplitude_arcsec)
        .unit("″")
        .label("amplitude")
        .range(Range::closed(
            0.0,
            36_000.0,
            "amplitude must be within 0…36000″",
        ))
        .error()
        .doc("amplitude a of a·sin(2πft + p), p random per trial")
        .module("base"),
    motion!(Number, frequency_hz)
        .unit("Hz")
        .label("frequency")
        .range(Range::above(0.0, 1e4, "frequency must be in (0, 10000] Hz"))
        .error()
        .doc("its frequency f")
        .module("base"),
    // [[base.sway]]
    axis!(sway).doc(
        "the angle it moves, as for `[[base.motion]]`; narrowband random sway (wind on a \
         suspension), one `[[base.sway]]` table a resonance",
    ),
    motion!(sway, Number, rms_arcsec)
        .unit("″")
        .label("rms")
        .range(RMS)
        .error()
        .doc(
            "rms angle of a second-order resonance driven by white noise: its stationary rms, \
             the process stepped exactly on the sampling grid (a Gaussian process)",
        )
        .module("base"),
    motion!(sway, Number, frequency_hz)
        .unit("Hz")
        .label("natural frequency")
        .range(Range::above(0.0, 1e4, "frequency must be in (0, 10000] Hz"))
        .error()
        .doc("natural frequency f0 of the resonance, PSD ∝ 1/((f0² − f²)² + (2ζ f0 f)²)")
        .module("base"),
    motion!(sway, Number, damping)
        .label("damping ratio")
        .range(Range::above(0.0, 1.0, "damping must be in (0, 1]"))
        .error()
        .doc("damping ratio ζ: the half-power width is ≈ 2ζ·f0 for small ζ")
        .module("base"),
    // [[base.vibration]]
    axis!(vibration).doc(
        "the angle it moves, as for `[[base.motion]]`; broadband random vibration (an engine, \
         a generator), one `[[base.vibration]]` table a band",
    ),
    motion!(vibration, Number, rms_arcsec)
        .unit("″")
        .label("rms")
        .range(RMS)
        .error()
        .doc(
            "rms angle of a flat PSD between the band edges (exactly, in every trial): a sum of \
             32 sinusoids drawn per trial",
        )
        .module("base"),
    motion!(vibration, Number, low_hz)
        .unit("Hz")
        .label("low edge")
        .range(BAND)
        .error()
        .doc("the band's lower edge")
        .module("base"),
    motion!(vibration, Number, high_hz)
        .unit("Hz")
        .label("high edge")
        .range(BAND)
        .error()
        .doc("the band's upper edge, above `low_hz`")
        .module("base"),
    // [triad]
    at!(Flag, triad.enabled)
        .label("enabled")
        .or(Value::Flag(false))
        .doc(
            "three gyros and three accelerometers, 120° apart round the spin axis (the paper's \
             §2.2), each with its table's errors and noise of its own",
        )
        .module("simulate"),
];

/// The rules between keys, checked in this order once every key is in its range.
pub static RULES: &[Rule] = &[
    Rule {
        key: "sampling.rate_hz",
        rule: "the platform may turn at most 45° between samples",
        value: |s, _| s.sampling.rate_hz,
        holds: |s, _| s.platform.rate_deg_s.abs() / s.sampling.rate_hz <= 45.0,
    },
    Rule {
        key: "sampling.duration_s",
        rule: DURATION,
        value: |s, _| s.sampling.duration_s,
        holds: |s, _| s.sampling.duration_s <= MAX_SAMPLES / s.sampling.rate_hz,
    },
    Rule {
        key: "platform.spin_up_s",
        rule: SPIN_UP,
        value: |s, _| s.platform.spin_up_s,
        holds: |s, _| s.platform.spin_up_s < s.sampling.duration_s,
    },
    Rule {
        key: "encoder.bits",
        rule: COUNT,
        value: |s, _| f64::from(s.encoder.bits),
        holds: |s, _| {
            s.encoder.bits == 0
                || s.platform.rate_deg_s == 0.0
                || 2f64.powi(s.encoder.bits as i32)
                    > 360.0 * s.sampling.rate_hz / s.platform.rate_deg_s.abs()
        },
    },
    Rule {
        key: "gyro.pulse_arcsec",
        rule: PULSES,
        value: |s, _| s.gyro.pulse_arcsec,
        holds: |s, _| {
            let turn = 3600.0 * (s.platform.rate_deg_s * s.gyro.skew_deg.to_radians().cos()).abs()
                / s.sampling.rate_hz;
            s.gyro.pulse_arcsec == 0.0
                || s.platform.rate_deg_s == 0.0
                || 8.0 * s.gyro.pulse_arcsec <= turn
        },
    },
    Rule {
        key: "sampling.jitter_s",
        rule: JITTER,
        value: |s, _| s.sampling.jitter_s,
        holds: |s, _| s.sampling.jitter_s <= 0.1 * (1.0 / s.sampling.rate_hz),
    },
    Rule {
        key: "gyro.skew_error_arcsec",
        rule: TRUE_SKEW,
        value: |s, _| s.gyro.skew_deg + s.gyro.skew_error_arcsec / 3600.0,
        holds: |s, _| {
            let skew = s.gyro.skew_deg + s.gyro.skew_error_arcsec / 3600.0;
            skew > 0.0 && skew <= 90.0
        },
    },
    Rule {
        key: "accelerometer.skew_error_arcsec",
        rule: TRUE_SKEW,
        value: |s, _| s.accelerometer.skew_deg + s.accelerometer.skew_error_arcsec / 3600.0,
        holds: |s, _| {
            let skew = s.accelerometer.skew_deg + s.accelerometer.skew_error_arcsec / 3600.0;
            skew > 0.0 && skew <= 90.0
        },
    },
    Rule {
        key: "gyro.pulse_arcsec",
        rule: "pulses need `output = \"increments\"`",
        value: |s, _| s.gyro.pulse_arcsec,
        holds: |s, _| s.gyro.pulse_arcsec == 0.0 || s.gyro.output == GyroOutput::Increment,
    },
    Rule {
        key: "gyro.delay_s",
        rule: DELAY,
        value: |s, _| s.gyro.delay_s,
        holds: |s, _| s.gyro.delay_s <= 1.0 / s.sampling.rate_hz,
    },
    Rule {
        key: "base.sway.N.frequency_hz",
        rule: NYQUIST,
        value: |s, i| s.base.sway[i].frequency_hz,
        holds: |s, i| s.base.sway[i].frequency_hz <= s.sampling.rate_hz / 2.0,
    },
    Rule {
        key: "base.vibration.N.high_hz",
        rule: "the band's upper edge must be above its lower edge (`high_hz` > `low_hz`)",
        value: |s, i| s.base.vibration[i].high_hz,
        holds: |s, i| s.base.vibration[i].high_hz > s.base.vibration[i].low_hz,
    },
    Rule {
        key: "base.vibration.N.high_hz",
        rule: NYQUIST,
        value: |s, i| s.base.vibration[i].high_hz,
        holds: |s, i| s.base.vibration[i].high_hz <= s.sampling.rate_hz / 2.0,
    },
];
