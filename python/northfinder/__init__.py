"""northfinder: dynamic gyro north finding from Python.

True north, pitch and roll from a ring laser gyro and a pendulous accelerometer spinning on a
single-axis platform, with the sensors' constant drifts: the same solver, simulator and
studies as the ``northfinder`` command line, with NumPy arrays in and dataclasses out.

    >>> import northfinder as nf
    >>> record, truth = nf.simulate("scenarios/paper.toml", seed=7)
    >>> sol = nf.solve(record, latitude_deg=truth.latitude_deg, height_m=truth.height_m)
    >>> sol.azimuth_deg, sol.azimuth_sigma_deg

Conventions (the CLI's; see the README): azimuth clockwise from true north to the body's
forward axis, in [0°, 360°); pitch nose-up positive; roll right-side-down positive; the platform
angle counter-clockwise seen from above. Every array is SI: seconds, radians, rad/s, m/s².
Results carry their units in their names (``_deg``, ``_arcmin``, ``_deg_h``, ``_ug``).

Refusals raise :class:`Error` (a ``ValueError``) with the CLI's message, which names the file or
column, the line or row, and the value. An answer that stands with a caveat carries it in
``Solution.warnings`` and is also issued as a :class:`Warning` through :mod:`warnings`, so that
it is seen in a notebook; ``warnings.simplefilter("ignore", northfinder.Warning)`` silences it.

Long calls (``montecarlo``, ``budget``, ``allan``, ``calibrate``, a big ``solve``) release the
GIL. They take ``progress=callable(done, total)``, called at most ten times a second; none is
drawn by default.
"""

from __future__ import annotations

import dataclasses
import json
import os
import warnings as _warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native

__all__ = [
    "Error",
    "Warning",
    "Record",
    "Solution",
    "Truth",
    "MonteCarlo",
    "Budget",
    "read_record",
    "solve",
    "simulate",
    "montecarlo",
    "budget",
    "allan",
    "calibrate",
]

Error = _native.Error
"""A refusal: bad input, or an answer the data cannot support (a ``ValueError``)."""


class Warning(UserWarning):  # noqa: A001 - the package's own, as ``northfinder.Warning``
    """A caveat an answer stands with (a gap, a spike, motion of the base, …)."""


Progress = Optional[Callable[[int, int], Any]]
Scenario = Union[str, "os.PathLike[str]", Mapping[str, Any]]

_METHODS = ("paper", "paper-bandpass", "sine", "optimal", "indexed")
_TIME, _ENCODER = "time_s", "encoder_rad"


def _column_names(gyro: str, channels: int) -> List[str]:
    """The columns of a record, in the order it is written."""
    unit = "rad_s" if gyro == "rate" else "dtheta_rad"
    if channels == 1:
        return [_TIME, _ENCODER, f"gyro_{unit}", "accel_m_s2"]
    return (
        [_TIME, _ENCODER]
        + [f"gyro{k}_{unit}" for k in (1, 2, 3)]
        + [f"accel{k}_m_s2" for k in (1, 2, 3)]
    )


def _check_array(name: str, value: Any) -> np.ndarray:
    """A column as the solver reads it in place: a 1-D, float64, C-contiguous NumPy array."""
    if not isinstance(value, np.ndarray):
        raise Error(
            f"column `{name}`: expected a NumPy array, got {type(value).__name__} "
            f"(numpy.asarray(it, dtype=float) makes one)"
        )
    if value.ndim != 1:
        raise Error(f"column `{name}`: expected a 1-D array, got shape {value.shape}")
    if value.dtype != np.float64:
        raise Error(
            f"column `{name}`: expected dtype float64, got {value.dtype} "
            f"(it.astype(float) converts it)"
        )
    if not value.flags["C_CONTIGUOUS"]:
        raise Error(
            f"column `{name}` is not contiguous (a strided view): "
            f"numpy.ascontiguousarray(it) copies it into one block"
        )
    return value


class Record:
    """A record of the instrument: one row per sample, its columns NumPy arrays by name.

    A pair record has the columns ``time_s`` (s), ``encoder_rad`` (rad, wrapped or unwrapped),
    ``gyro_rad_s`` (rad/s, the rate at the row's instant) or ``gyro_dtheta_rad`` (rad, the angle
    increment over the interval ending at the row's time), and ``accel_m_s2`` (m/s²). A triad
    record (the paper's three channels 120° apart) has ``gyro1_…``, ``gyro2_…``, ``gyro3_…`` and
    ``accel1_m_s2`` … ``accel3_m_s2`` in their place.

    ``record["gyro_rad_s"]`` gives a column; ``len(record)`` the rows. A record read from a file
    keeps each row's file line (``lines``), which errors and warnings name; one made from arrays
    is named by row index (0-based) in errors, and its warnings name lines as
    :meth:`Record.write` would write it (header on line 1, row k on line k + 2). A file's last
    line without its line feed is kept if it is whole (``unterminated`` its line) and left out
    if it is cut short, as a logger stopped mid-line leaves it (``cut`` its line); :func:`solve`
    warns of either.
    """

    __slots__ = ("columns", "gyro_output", "channels", "name", "lines", "unterminated", "cut")

    def __init__(
        self,
        columns: Dict[str, np.ndarray],
        *,
        gyro_output: str,
        channels: int,
        name: str,
        lines: Optional[np.ndarray] = None,
        unterminated: Optional[int] = None,
        cut: Optional[int] = None,
    ) -> None:
        self.columns = columns
        self.gyro_output = gyro_output
        self.channels = channels
        self.name = name
        self.lines = lines
        self.unterminated = unterminated
        # The line of a last line cut short (a logger stopped mid-line), left out of the rows.
        self.cut = cut

    @classmethod
    def from_arrays(
        cls,
        *,
        time_s: np.ndarray,
        encoder_rad: np.ndarray,
        gyro_rad_s: Optional[np.ndarray] = None,
        gyro_dtheta_rad: Optional[np.ndarray] = None,
        accel_m_s2: Optional[np.ndarray] = None,
        gyro1_rad_s: Optional[np.ndarray] = None,
        gyro2_rad_s: Optional[np.ndarray] = None,
        gyro3_rad_s: Optional[np.ndarray] = None,
        gyro1_dtheta_rad: Optional[np.ndarray] = None,
        gyro2_dtheta_rad: Optional[np.ndarray] = None,
        gyro3_dtheta_rad: Optional[np.ndarray] = None,
        accel1_m_s2: Optional[np.ndarray] = None,
        accel2_m_s2: Optional[np.ndarray] = None,
        accel3_m_s2: Optional[np.ndarray] = None,
        name: str = "arrays",
    ) -> "Record":
        """A record of arrays (1-D float64, C-contiguous, one length; SI units).

        Give exactly one gyro kind (rates ``gyro_rad_s`` or increments ``gyro_dtheta_rad``) and,
        for a triad, all three of each channel's columns. The arrays are held, not copied, and
        checked as a record file is: every value finite, time strictly increasing.
        """
        given = {k: v for k, v in locals().items() if k not in ("cls", "name") and v is not None}
        pair = {"gyro_rad_s", "gyro_dtheta_rad", "accel_m_s2"} & given.keys()
        triad = {k for k in given if k[:5] in ("gyro1", "gyro2", "gyro3")}
        triad |= {k for k in given if k[:6] in ("accel1", "accel2", "accel3")}
        if pair and triad:
            raise Error(
                f"record `{name}`: columns of a pair ({', '.join(sorted(pair))}) and of a triad "
                f"({', '.join(sorted(triad))}) together"
            )
        rate = any(k.endswith("_rad_s") for k in given)
        increment = any(k.endswith("_dtheta_rad") for k in given)
        if rate and increment:
            raise Error(
                f"record `{name}`: both rate (…_rad_s) and increment (…_dtheta_rad) gyro columns; "
                f"a record holds one kind"
            )
        gyro = "increment" if increment else "rate"
        channels = 3 if triad else 1
        names = _column_names(gyro, channels)
        missing = [n for n in names if n not in given]
        if missing:
            raise Error(f"record `{name}` is missing column `{missing[0]}`")
        columns = {n: _check_array(n, given[n]) for n in names}
        _native.check_columns(columns, gyro, channels, name)
        return cls(columns, gyro_output=gyro, channels=channels, name=name)

    @classmethod
    def from_columns(cls, columns: Any, *, name: str = "columns") -> "Record":
        """A record from any table of named columns: a dict of arrays, a pandas ``DataFrame``,
        a NumPy structured array. Its columns are found by the record file's names (a pair's
        or a triad's, rates or increments); other columns are ignored, as a record file's
        extra columns are. Each is taken as ``numpy.ascontiguousarray(column, dtype=float)``:
        no copy of a column that is already contiguous float64, a copy of any other; then the
        values are checked as :meth:`from_arrays` checks them.
        """
        names = getattr(getattr(columns, "dtype", None), "names", None)
        if names is None:
            try:
                names = list(columns.keys())
            except AttributeError:
                raise Error(
                    f"record `{name}`: expected a table of named columns (a dict, a DataFrame, "
                    f"a structured array), got {type(columns).__name__}"
                ) from None
        wanted = set(_column_names("rate", 1) + _column_names("increment", 1)
                     + _column_names("rate", 3) + _column_names("increment", 3))
        given = {}
        for column in names:
            if column not in wanted:
                continue
            try:
                given[column] = np.ascontiguousarray(columns[column], dtype=np.float64)
            except (TypeError, ValueError) as e:
                raise Error(f"record `{name}`, column `{column}`: not numbers ({e})") from None
        return cls.from_arrays(**given, name=name)

    def __len__(self) -> int:
        return len(self.columns[_TIME])

    def __getitem__(self, column: str) -> np.ndarray:
        return self.columns[column]

    def __contains__(self, column: object) -> bool:
        return column in self.columns

    def keys(self) -> List[str]:
        """The column names, in the order a record file has them."""
        return list(self.columns)

    @property
    def time_s(self) -> np.ndarray:
        """Sample times, s."""
        return self.columns[_TIME]

    @property
    def encoder_rad(self) -> np.ndarray:
        """The platform's angle from its encoder, rad."""
        return self.columns[_ENCODER]

    def to_dict(self) -> Dict[str, np.ndarray]:
        """The columns by name (the arrays themselves), e.g. for ``pandas.DataFrame(…)``."""
        return dict(self.columns)

    def write(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the record as the CLI's CSV (whole or not at all): it reads back bit for bit."""
        columns = {n: _check_array(n, self.columns[n]) for n in self.keys()}
        _native.write_record(os.fspath(path), columns, self.gyro_output, self.channels)

    def __repr__(self) -> str:
        kind = "triad" if self.channels == 3 else "pair"
        return (
            f"Record({self.name!r}: {len(self)} rows, {kind}, gyro {self.gyro_output}s, "
            f"columns {', '.join(self.keys())})"
        )


def read_record(path: Union[str, "os.PathLike[str]"]) -> Record:
    """Reads a record CSV file (the CLI's format: header, then one row per sample)."""
    name = os.fspath(path)
    columns, gyro, channels, lines, unterminated, cut = _native.read_record(name)
    return Record(
        columns,
        gyro_output=gyro,
        channels=channels,
        name=name,
        lines=lines,
        unterminated=unterminated,
        cut=cut,
    )


class _Answer:
    """What every result shares: the CLI's JSON object as a dict."""

    _raw: Dict[str, Any]

    def to_dict(self) -> Dict[str, Any]:
        """The answer as ``--json`` prints it (a deep copy)."""
        copy: Dict[str, Any] = json.loads(json.dumps(self._raw))
        return copy


def _fields_of(cls: type, raw: Mapping[str, Any]) -> Dict[str, Any]:
    return {f.name: raw.get(f.name, f.default) for f in dataclasses.fields(cls) if f.init and f.name != "_raw"}


@dataclass(frozen=True, repr=False)
class Solution(_Answer):
    """A solved record: every field ``northfinder solve --json`` has, in its units.

    ``azimuth_sigma_deg`` is the 1σ the record supports (white noise, its own scatter, the
    calibration's σ); ``warnings`` what the answer stands with; ``earth_rate_ratio`` the
    measured horizontal Earth rate against the site's (1 for a sound record), ``beside_ratio``
    the gyro's scatter against its white noise, ``turn_residual_arcsec`` the encoder's rms
    departure from a steady turn (a fraction of an arcsecond for a sound platform).
    """

    azimuth_deg: float
    pitch_deg: float
    roll_deg: float
    azimuth_sigma_deg: float
    pitch_sigma_deg: float
    roll_sigma_deg: float
    gyro_bias_deg_h: float
    accel_bias_ug: float
    method: str
    revolutions: int
    samples_used: int
    samples_total: int
    mean_rate_deg_s: float
    earth_rate_ratio: float
    beside_ratio: Optional[float]
    turn_residual_arcsec: Optional[float]
    window: str
    latitude_deg: float
    height_m: float
    gyro_column: str
    first_sample: int
    start_time_s: float
    warnings: List[str]
    gaps: Dict[str, Any]
    outliers: int
    sampling_interval_s: float
    calibration: Optional[Dict[str, Any]]
    channels: int = 1
    pair: Optional[List[int]] = None
    _raw: Dict[str, Any] = field(default_factory=dict, compare=False)

    @classmethod
    def _of(cls, raw: Dict[str, Any]) -> "Solution":
        return cls(**_fields_of(cls, raw), _raw=raw)

    def __repr__(self) -> str:
        return (
            f"Solution(azimuth {self.azimuth_deg:.5f}° ± {self.azimuth_sigma_deg * 60:.3f}′, "
            f"pitch {self.pitch_deg:.5f}°, roll {self.roll_deg:.5f}°, {self.method} method, "
            f"{self.revolutions} rev, {len(self.warnings)} warning(s))"
        )


def solve(
    record: Record,
    *,
    latitude_deg: float,
    height_m: float = 0.0,
    skew_deg: Optional[float] = None,
    method: str = "optimal",
    calibration: Optional[Union[str, "os.PathLike[str]"]] = None,
    linear_drift: bool = False,
    max_tilt_deg: float = 30.0,
    window: str = "auto",
    pair: Optional[Tuple[int, int]] = None,
    progress: Progress = None,
) -> Solution:
    """Solves a record: azimuth, pitch and roll with their σ, and the sensors' constant drifts.

    Parameters are ``northfinder solve``'s: ``latitude_deg`` (geodetic, north positive,
    |φ| ≤ 89°), ``height_m`` above the WGS84 ellipsoid, ``skew_deg`` of the sensors' axes from
    the spin axis (default arccos(1/√3) = 54.73561°), ``method`` (``"optimal"``, ``"paper"``,
    ``"paper-bandpass"``, ``"sine"``, ``"indexed"``), a ``calibration`` file from
    :func:`calibrate`, ``linear_drift`` (fit a drifting bias), ``max_tilt_deg`` (beyond it the
    answer is refused), ``window`` (``"auto"``, ``"rectangular"``, ``"tapered"``) and, for a
    triad, ``pair=(g, a)`` (1…3 each) to solve one gyro with one accelerometer.
    ``progress(rows_read, rows)`` is told how far the solver has read a big record (every
    65 536 rows, at most ten times a second; the band-pass reads it twice), then
    ``(rows, rows)``.

    The answer equals the CLI's on the same data, bit for bit. Its warnings are also issued
    as :class:`Warning`.
    """
    if not isinstance(record, Record):
        raise Error(f"expected a northfinder.Record, got {type(record).__name__}")
    columns = {n: _check_array(n, record.columns[n]) for n in _column_names(record.gyro_output, record.channels) if n in record.columns}
    raw = json.loads(
        _native.solve(
            columns,
            record.gyro_output,
            record.channels,
            record.name,
            record.lines,
            record.unterminated,
            latitude_deg=float(latitude_deg),
            height_m=float(height_m),
            skew_deg=None if skew_deg is None else float(skew_deg),
            method=method,
            calibration=None if calibration is None else os.fspath(calibration),
            linear_drift=bool(linear_drift),
            max_tilt_deg=float(max_tilt_deg),
            window=window,
            pair=None if pair is None else (int(pair[0]), int(pair[1])),
            progress=progress,
            cut=record.cut,
        )
    )
    solution = Solution._of(raw)
    for w in solution.warnings:
        _warnings.warn(f"{record.name}: {w}", Warning, stacklevel=2)
    return solution


def _scenario_source(scenario: Scenario) -> Tuple[str, str]:
    """How the native side reads a scenario: a file, TOML text, or a table as JSON."""
    if isinstance(scenario, Mapping):
        return "json", json.dumps(scenario)
    if isinstance(scenario, os.PathLike):
        return "path", os.fspath(scenario)
    if isinstance(scenario, str):
        # TOML text has a line break or an assignment; a path has neither.
        if "\n" in scenario or "=" in scenario:
            return "toml", scenario
        return "path", scenario
    raise Error(
        f"scenario: expected a path, TOML text or a dict, got {type(scenario).__name__}"
    )


def _overrides(set: Optional[Mapping[str, Any]]) -> List[str]:  # noqa: A002 - the CLI's --set
    """``--set table.key=value`` of each item, the value in TOML syntax."""
    out = []
    for key, value in (set or {}).items():
        if isinstance(value, (bool, int, float, str)):
            text = json.dumps(value)  # a TOML value too: true, 3, 1e-05, "rate"
        else:
            raise Error(f"set: `{key}` = {value!r}: a value is a number, a bool or a string")
        out.append(f"{key}={text}")
    return out


@dataclass(frozen=True, repr=False)
class Truth(_Answer):
    """What a simulated record was made from, in the scenario's own units."""

    azimuth_deg: float
    pitch_deg: float
    roll_deg: float
    gyro_bias_deg_h: float
    accel_bias_ug: float
    latitude_deg: float
    height_m: float
    gyro_skew_deg: float
    accel_skew_deg: float
    seed: int
    _raw: Dict[str, Any] = field(default_factory=dict, compare=False)

    def __repr__(self) -> str:
        return (
            f"Truth(azimuth {self.azimuth_deg}°, pitch {self.pitch_deg}°, roll {self.roll_deg}°, "
            f"latitude {self.latitude_deg}°, seed {self.seed})"
        )


def simulate(
    scenario: Scenario, *, seed: int = 1, set: Optional[Mapping[str, Any]] = None  # noqa: A002
) -> Tuple[Record, Truth]:
    """Simulates a record of a scenario, as ``northfinder simulate --seed SEED`` writes it.

    ``scenario`` is a scenario file's path, its TOML text, or a dict of its tables (the keys
    of ``scenarios/README.md``); ``set`` overrides keys, ``{"sampling.duration_s": 144}``, as
    the CLI's ``--set``. The record is Monte Carlo trial 0 of ``seed``.
    """
    kind, source = _scenario_source(scenario)
    columns, gyro, channels, truth = _native.simulate(kind, source, _overrides(set), int(seed))
    name = f"simulated {source if kind == 'path' else '<' + kind + '>'}, seed {seed}"
    record = Record(columns, gyro_output=gyro, channels=channels, name=name)
    raw = json.loads(truth)
    return record, Truth(**_fields_of(Truth, raw), _raw=raw)


@dataclass(frozen=True, repr=False)
class MonteCarlo(_Answer):
    """A Monte Carlo: the summary ``northfinder montecarlo --json`` prints, and every trial.

    Each ``*_error_*`` field is the statistics of estimate − truth (``mean``, ``std``, ``rms``,
    ``max_abs``) in its unit; ``trials`` is their number. ``per_trial`` holds one array per
    figure, one entry per trial (the columns of ``--per-trial``): ``trial``,
    ``azimuth_error_arcmin``, ``azimuth_sigma_arcmin``, ``azimuth_deg``, … — ready for
    ``pandas.DataFrame(mc.per_trial)``.
    """

    scenario: str
    trials: int
    method: str
    seed: int
    azimuth_error_arcmin: Dict[str, float]
    pitch_error_arcsec: Dict[str, float]
    roll_error_arcsec: Dict[str, float]
    gyro_bias_error_deg_h: Dict[str, float]
    accel_bias_error_ug: Dict[str, float]
    azimuth_crlb_arcmin: float
    azimuth_expected_sigma_arcmin: float
    azimuth_reported_sigma_arcmin: float
    azimuth_budget_sigma_arcmin: Optional[float]
    azimuth_budget_bias_arcmin: Optional[float]
    azimuth_within_2sigma_fraction: float
    base_motion_warned_fraction: float
    sway_warned_fraction: float
    tapered_fraction: float
    wall_s: float
    threads: int
    per_trial: Dict[str, np.ndarray] = field(default_factory=dict, compare=False)
    _raw: Dict[str, Any] = field(default_factory=dict, compare=False)

    def __repr__(self) -> str:
        az = self.azimuth_error_arcmin
        return (
            f"MonteCarlo({self.trials} trials, {self.method} method: azimuth "
            f"error {az['mean']:+.4f} ± {az['std']:.4f}′ against the bound "
            f"{self.azimuth_crlb_arcmin:.4f}′, within 2σ {100 * self.azimuth_within_2sigma_fraction:.1f}%)"
        )


def montecarlo(
    scenario: Scenario,
    *,
    trials: int,
    seed: int = 1,
    method: str = "optimal",
    set: Optional[Mapping[str, Any]] = None,  # noqa: A002
    calibration: Optional[Union[str, "os.PathLike[str]"]] = None,
    progress: Progress = None,
) -> MonteCarlo:
    """Simulates and solves ``trials`` records of a scenario and summarises their errors.

    Trial i uses the random stream (seed, i), whatever the threads: the same trials as
    ``northfinder montecarlo --seed SEED``. ``progress(done, total)`` is called as trials end.
    """
    kind, source = _scenario_source(scenario)
    summary, per_trial = _native.monte_carlo(
        kind,
        source,
        _overrides(set),
        trials=int(trials),
        seed=int(seed),
        method=method,
        calibration=None if calibration is None else os.fspath(calibration),
        progress=progress,
    )
    raw = json.loads(summary)
    fields = _fields_of(MonteCarlo, raw)
    fields.pop("per_trial", None)
    return MonteCarlo(**fields, per_trial=per_trial, _raw=raw)


@dataclass(frozen=True, repr=False)
class Budget(_Answer):
    """The error budget of each method the scenario allows (``northfinder budget --json``).

    ``methods[name]`` has its ``terms`` (each ``{term, kind, azimuth_arcmin}``: a σ or a
    bias) and totals ``azimuth_sigma_arcmin``, ``azimuth_bias_arcmin``, ``azimuth_rms_arcmin``.
    """

    scenario: str
    methods: Dict[str, Dict[str, Any]]
    _raw: Dict[str, Any] = field(default_factory=dict, compare=False)

    def __repr__(self) -> str:
        parts = ", ".join(
            f"{m} σ {b['azimuth_sigma_arcmin']:.4f}′" for m, b in self.methods.items()
        )
        return f"Budget({self.scenario}: {parts})"


def budget(
    scenario: Scenario,
    *,
    set: Optional[Mapping[str, Any]] = None,  # noqa: A002
    calibration: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Budget:
    """Predicts a scenario's azimuth error term by term for each method, without a Monte Carlo."""
    kind, source = _scenario_source(scenario)
    raw = json.loads(
        _native.budget(
            kind, source, _overrides(set), None if calibration is None else os.fspath(calibration)
        )
    )
    return Budget(**_fields_of(Budget, raw), _raw=raw)


@dataclass(frozen=True, repr=False)
class Allan(_Answer):
    """The Allan deviation of a static log and its IEEE Std 952 terms (``allan --json``).

    ``columns`` has, per sensor column, its ``adev`` curve (τ, deviation and its 95% interval)
    and its ``terms``; ``warnings`` what the log showed.
    """

    log: str
    rows: int
    dt_s: float
    confidence: float
    warnings: List[str]
    columns: List[Dict[str, Any]]
    _raw: Dict[str, Any] = field(default_factory=dict, compare=False)

    def __repr__(self) -> str:
        names = ", ".join(c["column"] for c in self.columns)
        return f"Allan({self.log}: {self.rows} rows, columns {names})"


def allan(
    log: Union[str, "os.PathLike[str]"],
    *,
    columns: Optional[List[str]] = None,
    per_decade: int = 10,
    progress: Progress = None,
) -> Allan:
    """The Allan deviation of a static sensor log (CSV), with the noise terms read off it.

    ``progress(rows_read, 0)`` is told the rows read so far (the total is not known ahead),
    then ``progress(rows, rows)`` at the end.
    """
    raw = json.loads(
        _native.allan(os.fspath(log), list(columns or []), int(per_decade), progress)
    )
    result = Allan(**_fields_of(Allan, raw), _raw=raw)
    for w in result.warnings:
        _warnings.warn(f"{result.log}: {w}", Warning, stacklevel=2)
    return result


@dataclass(frozen=True, repr=False)
class Calibration(_Answer):
    """A calibration made from a campaign (``northfinder calibrate --json``); its file is
    ``calibration``. ``methods`` has, per method, its ``parameters`` (each name, value, σ,
    unit, and the truth for a simulated campaign), what it ``refused`` and why, ``chi2``, ``dof``.
    """

    manifest: str
    calibration: str
    methods: List[Dict[str, Any]]
    _raw: Dict[str, Any] = field(default_factory=dict, compare=False)

    def __repr__(self) -> str:
        names = ", ".join(m["method"] for m in self.methods)
        return f"Calibration({self.calibration!r} from {self.manifest!r}: {names})"


def calibrate(
    manifest: Union[str, "os.PathLike[str]"],
    *,
    latitude_deg: float,
    output: Union[str, "os.PathLike[str]"],
    height_m: float = 0.0,
    skew_deg: Optional[float] = None,
    methods: Optional[List[str]] = None,
    serial: str = "",
    date: str = "",
    progress: Progress = None,
) -> Calibration:
    """Calibrates the instrument from a campaign's manifest and writes the calibration file
    ``output`` that ``solve(…, calibration=…)`` applies. ``methods`` default: paper, sine,
    optimal. ``progress(records_done, records)`` is told of each record solved.
    """
    raw = json.loads(
        _native.calibrate(
            os.fspath(manifest),
            latitude_deg=float(latitude_deg),
            height_m=float(height_m),
            skew_deg=None if skew_deg is None else float(skew_deg),
            methods=list(methods or []),
            output=os.fspath(output),
            serial=serial,
            date=date,
            progress=progress,
        )
    )
    return Calibration(**_fields_of(Calibration, raw), _raw=raw)
