"""Type stubs of the native module (Rust, PyO3). Use the package's own functions instead:
``northfinder.solve`` and the rest check their arguments and wrap these answers."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

F64 = npt.NDArray[np.float64]
U64 = npt.NDArray[np.uint64]
Progress = Optional[Callable[[int, int], Any]]

class Error(ValueError):
    """A refusal: bad input, or an answer the data cannot support. Its message is the CLI's."""

def check_columns(
    columns: Dict[str, F64], gyro: str, channels: int, name: str, lines: Optional[U64] = None
) -> int:
    """Checks a record's values (finite, time increasing, one length); gives its rows."""

def read_record(
    path: str,
) -> Tuple[Dict[str, F64], str, int, U64, Optional[int], Optional[int]]:
    """A record file's columns, gyro output (rate|increment), channels (1|3), each row's file
    line, the line of an unterminated last row, and that of a last line cut short (left out)."""

def write_record(path: str, columns: Dict[str, F64], gyro: str, channels: int) -> None:
    """Writes columns as a record CSV (whole or not at all)."""

def solve(
    columns: Dict[str, F64],
    gyro: str,
    channels: int,
    name: str,
    lines: Optional[U64],
    unterminated: Optional[int],
    *,
    latitude_deg: float,
    height_m: float,
    skew_deg: Optional[float],
    method: str,
    calibration: Optional[str],
    linear_drift: bool,
    max_tilt_deg: float,
    window: str,
    pair: Optional[Tuple[int, int]],
    progress: Progress = None,
    cut: Optional[int] = None,
) -> str:
    """``solve --json``'s object, as JSON text."""

def simulate(
    kind: str, source: str, overrides: List[str], seed: int
) -> Tuple[Dict[str, F64], str, int, str]:
    """A scenario's record (columns, gyro output, channels) and its truth as JSON text."""

def monte_carlo(
    kind: str,
    source: str,
    overrides: List[str],
    *,
    trials: int,
    seed: int,
    method: str,
    calibration: Optional[str],
    progress: Progress,
) -> Tuple[str, Dict[str, npt.NDArray[Any]]]:
    """``montecarlo --json``'s summary as JSON text, and the per-trial arrays."""

def budget(kind: str, source: str, overrides: List[str], calibration: Optional[str]) -> str:
    """``budget --json``'s object, as JSON text."""

def allan(path: str, columns: List[str], per_decade: int, progress: Progress) -> str:
    """``allan --json``'s object, as JSON text."""

def calibrate(
    manifest: str,
    *,
    latitude_deg: float,
    height_m: float,
    skew_deg: Optional[float],
    methods: List[str],
    output: str,
    serial: str,
    date: str,
    progress: Progress,
) -> str:
    """``calibrate --json``'s object, as JSON text (the calibration written to ``output``)."""
