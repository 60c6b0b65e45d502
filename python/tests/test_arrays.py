"""Bad arrays: each a clear `northfinder.Error` that names the column and, for a value, its row."""

import numpy as np
import pytest

import northfinder as nf
from conftest import VECTORS


@pytest.fixture(scope="module")
def columns():
    return nf.read_record(VECTORS / "paper-noisy-seed42.csv").to_dict()


def refused(columns, *needles):
    with pytest.raises(nf.Error) as e:
        nf.Record.from_arrays(**columns)
    for needle in needles:
        assert needle in str(e.value), (needle, str(e.value))
    assert isinstance(e.value, ValueError)
    return str(e.value)


def test_different_lengths(columns):
    c = dict(columns, accel_m_s2=columns["accel_m_s2"][:-1].copy())
    refused(c, "column `accel_m_s2` has 7199 rows", "`time_s` 7200")


def test_nan_names_its_column_and_row(columns):
    gyro = columns["gyro_rad_s"].copy()
    gyro[1234] = np.nan
    message = refused(dict(columns, gyro_rad_s=gyro), "row 1234", "column `gyro_rad_s`", "NaN")
    assert message.startswith("record `arrays`")


def test_infinity(columns):
    enc = columns["encoder_rad"].copy()
    enc[7] = np.inf
    refused(dict(columns, encoder_rad=enc), "row 7", "column `encoder_rad`", "inf")


def test_wrong_dtype(columns):
    refused(dict(columns, time_s=columns["time_s"].astype(np.float32)), "column `time_s`",
            "float64", "float32")
    refused(dict(columns, encoder_rad=np.arange(7200)), "column `encoder_rad`", "int64")


def test_not_contiguous(columns):
    both = np.stack([columns["accel_m_s2"], columns["accel_m_s2"]], axis=1)
    refused(dict(columns, accel_m_s2=both[:, 0]), "column `accel_m_s2` is not contiguous",
            "ascontiguousarray")


def test_not_1d_and_not_an_array(columns):
    refused(dict(columns, gyro_rad_s=columns["gyro_rad_s"].reshape(-1, 1)), "column `gyro_rad_s`",
            "1-D", "(7200, 1)")
    refused(dict(columns, gyro_rad_s=list(columns["gyro_rad_s"])), "column `gyro_rad_s`",
            "NumPy array", "list")


def test_empty():
    empty = np.empty(0)
    refused(dict(time_s=empty, encoder_rad=empty, gyro_rad_s=empty, accel_m_s2=empty), "empty")


def test_time_not_increasing(columns):
    t = columns["time_s"].copy()
    t[100] = t[99]
    refused(dict(columns, time_s=t), "row 100", "column `time_s`", "does not increase")


def test_missing_and_mixed_columns(columns):
    c = dict(columns)
    del c["accel_m_s2"]
    refused(c, "missing column `accel_m_s2`")
    refused(dict(columns, gyro_dtheta_rad=columns["gyro_rad_s"]), "both rate", "increment")
    refused(dict(columns, gyro1_rad_s=columns["gyro_rad_s"]), "a pair", "a triad")
    triad = {k: columns[k] for k in ("time_s", "encoder_rad")}
    triad.update(gyro1_rad_s=columns["gyro_rad_s"], gyro2_rad_s=columns["gyro_rad_s"],
                 accel1_m_s2=columns["accel_m_s2"])
    refused(triad, "missing column `gyro3_rad_s`")


def test_arrays_changed_after_they_were_checked_are_checked_again(columns):
    """The solver reads the arrays in place when it solves: a NaN put in since is refused."""
    gyro = columns["gyro_rad_s"].copy()
    record = nf.Record.from_arrays(**dict(columns, gyro_rad_s=gyro))
    gyro[42] = np.nan
    with pytest.raises(nf.Error, match=r"row 42, column `gyro_rad_s`"):
        nf.solve(record, latitude_deg=30)


def test_a_solve_error_of_arrays_names_its_row(columns):
    """Too short for a revolution: refused, as the CLI refuses such a file."""
    short = {k: np.ascontiguousarray(v[:500]) for k, v in columns.items()}
    with pytest.raises(nf.Error, match="revolution"):
        nf.solve(nf.Record.from_arrays(**short), latitude_deg=30)


def test_from_columns_takes_tables_and_ignores_extra_columns(columns):
    """A dict with an extra column and a list for a column, and a structured array (its fields
    are strided views): the same record as the float64 arrays; text is refused by column."""
    plain = nf.Record.from_arrays(**columns)
    table = dict(columns, note=np.arange(len(plain)), gyro_rad_s=list(columns["gyro_rad_s"]))
    got = nf.Record.from_columns(table)
    for name in plain.keys():
        assert np.array_equal(got[name], plain[name]), name
    assert "note" not in got and got["time_s"] is columns["time_s"]  # no copy where none is needed
    structured = np.zeros(len(plain), dtype=[(n, "f8") for n in plain.keys()] + [("x", "i4")])
    for name in plain.keys():
        structured[name] = plain[name]
    again = nf.Record.from_columns(structured)
    assert all(np.array_equal(again[n], plain[n]) for n in plain.keys())
    with pytest.raises(nf.Error, match=r"column `accel_m_s2`: not numbers"):
        nf.Record.from_columns(dict(columns, accel_m_s2=np.array(["a"] * len(plain))))
    with pytest.raises(nf.Error, match="table of named columns"):
        nf.Record.from_columns([1, 2, 3])
