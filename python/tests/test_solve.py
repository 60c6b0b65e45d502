"""`solve` from Python against the CLI (bit for bit) and against the shared vectors' truths."""

import json
import math
import warnings

import numpy as np
import pytest

import northfinder as nf
from conftest import PAPER, VECTORS, cli_error, cli_json

METHODS = ["paper", "sine", "optimal"]


def site_of(vector):
    return vector["site"]["latitude_deg"], vector["site"]["height_m"]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("record", ["paper-noiseless.csv", "south-reversed-3rev.csv",
                                    "paper-noisy-seed42.csv"])
def test_shared_vectors_equal_the_cli_to_the_bit(vectors, record, method):
    """Every field of `solve --json`, floats compared with ==, from a file and from arrays."""
    vector = next(v for v in vectors if v["record"] == record)
    lat, h = site_of(vector)
    path = VECTORS / record
    expected = cli_json("solve", path, "--latitude-deg", lat, "--height-m", h, "--method", method)
    read = nf.read_record(path)
    got = nf.solve(read, latitude_deg=lat, height_m=h, method=method)
    assert got.to_dict() == expected
    # The same rows as arrays (no file lines): the same answer, field for field.
    arrays = nf.Record.from_arrays(**read.to_dict())
    assert nf.solve(arrays, latitude_deg=lat, height_m=h, method=method).to_dict() == expected


@pytest.mark.parametrize("record", ["paper-noiseless.csv", "south-reversed-3rev.csv"])
def test_noise_free_vectors_give_their_truth(vectors, record):
    """An independent implementation's truth (vectors/README.md): better than 0.001″."""
    vector = next(v for v in vectors if v["record"] == record)
    lat, h = site_of(vector)
    sol = nf.solve(nf.read_record(VECTORS / record), latitude_deg=lat, height_m=h, method="sine")
    truth = vector["truth"]
    arcsec = 1 / 3600
    wrapped = (sol.azimuth_deg - truth["azimuth_deg"] + 180) % 360 - 180
    assert abs(wrapped) < 1e-3 * arcsec
    assert abs(sol.pitch_deg - truth["pitch_deg"]) < 1e-3 * arcsec
    assert abs(sol.roll_deg - truth["roll_deg"]) < 1e-3 * arcsec
    assert sol.method == "sine" and sol.warnings == []


def test_the_solution_has_every_field_of_the_json():
    sol = nf.solve(nf.read_record(VECTORS / "paper-noisy-seed42.csv"), latitude_deg=30.0,
                   height_m=50.0)
    raw = sol.to_dict()
    for key, value in raw.items():
        assert getattr(sol, key) == value, key
    assert sol.method == "optimal"  # the default, as the CLI's
    assert 0.0 < sol.azimuth_sigma_deg * 60 < 1.0  # arcmin: the paper's instrument, ~0.3′


def test_a_triad_record_equals_the_cli(tmp_path):
    """The paper's three channels combined, and one pairing, from Python and from the CLI."""
    record, truth = nf.simulate(PAPER, seed=3, set={"triad.enabled": True})
    assert record.channels == 3 and "gyro2_rad_s" in record and "accel3_m_s2" in record
    path = tmp_path / "triad.csv"
    record.write(path)
    site = ["--latitude-deg", truth.latitude_deg, "--height-m", truth.height_m]
    kw = dict(latitude_deg=truth.latitude_deg, height_m=truth.height_m)
    combined = nf.solve(record, **kw)
    assert combined.to_dict() == cli_json("solve", path, *site)
    assert combined.channels == 3 and combined.pair is None
    paired = nf.solve(record, **kw, pair=(2, 3))
    assert paired.to_dict() == cli_json("solve", path, *site, "--pair", "2,3")
    assert paired.pair == [2, 3]
    # Read back, the same rows bit for bit.
    back = nf.read_record(path)
    for name in record.keys():
        assert np.array_equal(back[name], record[name]), name


def test_increments_equal_the_cli(tmp_path):
    record, truth = nf.simulate(PAPER, seed=5, set={"gyro.output": "increments"})
    assert record.gyro_output == "increment" and "gyro_dtheta_rad" in record
    path = tmp_path / "inc.csv"
    record.write(path)
    expected = cli_json("solve", path, "--latitude-deg", 30, "--height-m", 50)
    assert nf.solve(record, latitude_deg=30, height_m=50).to_dict() == expected
    assert expected["gyro_column"] == "gyro_dtheta_rad"


def test_a_simulated_record_round_trips_through_from_arrays():
    record, truth = nf.simulate(PAPER, seed=11)
    again = nf.Record.from_arrays(**record.to_dict())
    kw = dict(latitude_deg=truth.latitude_deg, height_m=truth.height_m)
    assert nf.solve(again, **kw).to_dict() == nf.solve(record, **kw).to_dict()
    # Held, not copied.
    assert again["gyro_rad_s"] is record["gyro_rad_s"]
    # And it is the CLI's `simulate` of the same seed.
    assert truth.seed == 11 and truth.azimuth_deg == 60.0


def test_a_scenario_as_toml_text_or_dict_is_the_file():
    import tomllib

    text = PAPER.read_text()
    table = tomllib.loads(text)
    by_path, _ = nf.simulate(PAPER, seed=2)
    by_text, _ = nf.simulate(text, seed=2)
    by_dict, _ = nf.simulate(table, seed=2)
    for name in by_path.keys():
        assert np.array_equal(by_path[name], by_text[name])
        assert np.array_equal(by_path[name], by_dict[name])


def test_refusals_carry_the_cli_message(tmp_path):
    """A latitude too close to the pole, a bad method, a record whose Earth rate is wrong."""
    path = VECTORS / "paper-noisy-seed42.csv"
    record = nf.read_record(path)
    with pytest.raises(nf.Error) as e:
        nf.solve(record, latitude_deg=89.5)
    assert str(e.value) == cli_error("solve", path, "--latitude-deg", "89.5")
    assert isinstance(e.value, ValueError)
    with pytest.raises(nf.Error, match="method `north` is not one of: paper, paper-bandpass"):
        nf.solve(record, latitude_deg=30, method="north")
    # A file whose line 5 holds a NaN: the reader's message, file, line and column included.
    lines = path.read_text().splitlines()
    fields = lines[4].split(",")
    fields[2] = "NaN"
    lines[4] = ",".join(fields)
    bad = tmp_path / "nan.csv"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(nf.Error) as e:
        nf.read_record(bad)
    message = str(e.value)
    assert message == cli_error("solve", bad, "--latitude-deg", "30")
    assert "line 5" in message and "gyro_rad_s" in message


def test_a_gap_warns_and_names_its_line(tmp_path):
    """Rows cut out of the record: the answer stands, with a warning that names the gap."""
    record = nf.read_record(VECTORS / "paper-noisy-seed42.csv")
    keep = np.ones(len(record), bool)
    keep[3000:3200] = False  # 2 s at 100 Hz
    cut = nf.Record.from_arrays(**{k: np.ascontiguousarray(v[keep]) for k, v in record.columns.items()})
    with pytest.warns(nf.Warning, match="gap"):
        sol = nf.solve(cut, latitude_deg=30, height_m=50)
    path = tmp_path / "gap.csv"
    cut.write(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", nf.Warning)
        again = nf.solve(nf.read_record(path), latitude_deg=30, height_m=50)
    assert again.to_dict() == sol.to_dict() == cli_json("solve", path, "--latitude-deg", 30,
                                                         "--height-m", 50)
    assert sol.gaps["count"] == 1 and math.isclose(sol.gaps["longest_s"], 2.01, abs_tol=0.011)


def test_a_last_line_cut_short_is_left_out_and_named(tmp_path):
    """A logger stopped mid-line: the last line, without its line feed and short of fields, is
    left out with a warning naming it, and the answer is the CLI's."""
    # Three revolutions and a bit (a noise-free vector, south of the equator, spun clockwise).
    text = (VECTORS / "south-reversed-3rev.csv").read_text()
    path = tmp_path / "cut.csv"
    path.write_text(text.rstrip("\n").rsplit(",", 1)[0])  # the last value and its comma gone
    record = nf.read_record(path)
    lines = text.count("\n")  # the header and the rows
    assert record.cut == lines and len(record) == lines - 2
    with pytest.warns(nf.Warning, match="cut short"):
        sol = nf.solve(record, latitude_deg=-42.5, height_m=0)
    assert sol.to_dict() == cli_json("solve", path, "--latitude-deg", -42.5, "--height-m", 0)
    assert abs(sol.azimuth_deg - 300.0) < 1e-6


def test_solves_on_threads_equal_the_solves_in_turn():
    """`solve` lets go of the GIL: records solved on a thread pool give the answers solved one
    after another, in the same order."""
    from concurrent.futures import ThreadPoolExecutor

    records = [nf.simulate(PAPER, seed=s)[0] for s in range(8)]
    kw = dict(latitude_deg=30.0, height_m=50.0)
    in_turn = [nf.solve(r, **kw).to_dict() for r in records]
    with ThreadPoolExecutor(max_workers=4) as pool:
        on_threads = [s.to_dict() for s in pool.map(lambda r: nf.solve(r, **kw), records)]
    assert on_threads == in_turn


def test_a_big_solve_reports_its_progress():
    """A record of 20 revolutions (144 000 rows at 100 Hz): told how far the solver has read,
    in order, ending with (rows, rows); the answer is the one solved without a callback."""
    record, truth = nf.simulate(PAPER, seed=4, set={"sampling.duration_s": 1440})
    seen = []
    kw = dict(latitude_deg=truth.latitude_deg, height_m=truth.height_m)
    sol = nf.solve(record, **kw, progress=lambda done, total: seen.append((done, total)))
    assert sol.to_dict() == nf.solve(record, **kw).to_dict()
    assert seen[-1] == (len(record), len(record)) and len(seen) >= 2
    assert all(t == len(record) for _, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
