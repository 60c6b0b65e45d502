"""The studies from Python: the CLI's answers, per-trial arrays, progress, and the GIL let go."""

import csv
import threading

import numpy as np
import pytest

import northfinder as nf
from conftest import PAPER, ROOT, cli, cli_json

# Figures that time the run, not what it computed.
TIMING = ("wall_s",)


def without(d, keys):
    return {k: v for k, v in d.items() if k not in keys}


def test_montecarlo_equals_the_cli_and_its_per_trial_file(tmp_path):
    per_trial = tmp_path / "trials.csv"
    expected = cli_json("montecarlo", "--scenario", PAPER, "--trials", 200, "--seed", 4,
                        "--method", "paper", "--per-trial", per_trial)
    mc = nf.montecarlo(str(PAPER), trials=200, seed=4, method="paper")
    assert without(mc.to_dict(), TIMING) == without(expected, TIMING)
    assert mc.trials == 200 and mc.method == "paper"
    with open(per_trial) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 200
    for name in rows[0]:
        want = np.array([float(r[name]) for r in rows])
        assert np.array_equal(mc.per_trial[name], want), name
    # The summary is the statistics of the arrays.
    err = mc.per_trial["azimuth_error_arcmin"]
    assert np.isclose(err.mean(), mc.azimuth_error_arcmin["mean"], rtol=1e-12, atol=1e-15)
    assert np.isclose(err.std(ddof=1), mc.azimuth_error_arcmin["std"], rtol=1e-9)


def test_montecarlo_is_at_its_bound():
    """The optimal method on the paper's instrument: σ at the Cramér–Rao bound. Over 2000
    trials a sample σ is uncertain by 1/√(2·1999) = 1.6%; 5% is three of those."""
    mc = nf.montecarlo(PAPER, trials=2000, seed=9)
    assert mc.method == "optimal"
    assert abs(mc.azimuth_error_arcmin["std"] / mc.azimuth_crlb_arcmin - 1) < 0.05
    # Each trial's own σ is honest: 95.4% within 2σ; over 2000 trials the fraction's 1σ is
    # √(0.954·0.046/2000) = 0.47%, so 93.5% is four of those below.
    assert mc.azimuth_within_2sigma_fraction > 0.935


def test_progress_is_called_from_the_workers_with_the_gil_let_go():
    """The callback is called from rayon's threads, which can take the GIL only because the
    call let it go; and while it runs, a Python thread of ours runs too."""
    calls, threads = [], set()

    def progress(done, total):
        calls.append((done, total))
        threads.add(threading.get_ident())

    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.01)

    beside = threading.Thread(target=tick)
    beside.start()
    try:
        nf.montecarlo(PAPER, trials=4000, seed=1, method="paper", progress=progress,
                      set={"sampling.duration_s": 144})
    finally:
        stop.set()
        beside.join()
    assert calls[-1] == (4000, 4000)
    assert all(0 < d <= t == 4000 for d, t in calls)
    assert len(ticks) > 1


def test_an_exception_in_progress_is_raised():
    def progress(done, total):
        raise RuntimeError("stop")

    with pytest.raises(RuntimeError, match="stop"):
        nf.montecarlo(PAPER, trials=50, progress=progress)


def test_bad_scenarios_and_overrides_are_refused():
    with pytest.raises(nf.Error, match="nosuch.toml"):
        nf.montecarlo("nosuch.toml", trials=10)
    with pytest.raises(nf.Error, match="trials must be at least 1"):
        nf.montecarlo(PAPER, trials=0)
    with pytest.raises(nf.Error, match="unknown field `no_such_key`"):
        nf.simulate(PAPER, set={"gyro.no_such_key": 1.0})
    with pytest.raises(nf.Error, match="a value is a number, a bool or a string"):
        nf.simulate(PAPER, set={"gyro.white_noise_deg_h": [1, 2]})


def test_budget_equals_the_cli():
    expected = cli_json("budget", "--scenario", PAPER)
    got = nf.budget(str(PAPER))
    assert got.to_dict() == expected
    assert set(got.methods) >= {"paper", "optimal"}


def test_allan_equals_the_cli(tmp_path):
    log = tmp_path / "static.csv"
    cli("simulate", "--scenario", ROOT / "scenarios/navigation-grade.toml", "--seed", 7,
        "--set", "sampling.duration_s=600", "--set",
        "platform.index={positions=2,dwell_s=1e6,move_s=1}", "--out", log)
    expected = cli_json("allan", log)
    seen = []
    with pytest.warns(nf.Warning, match="pulses"):
        got = nf.allan(log, progress=lambda rows, total: seen.append(rows))
    assert got.to_dict() == expected
    assert got.rows == expected["rows"] and seen[-1] == got.rows


def test_calibrate_equals_the_cli(tmp_path):
    """The paper's instrument with a 15″ gyro offset, 4 headings each spun both ways (as the
    CLI's own calibrate test)."""
    text = PAPER.read_text().replace("[gyro]", "[gyro]\nazimuth_offset_error_arcsec = 15.0")
    for h in (0, 90, 180, 270):
        for r in (5.0, -5.0):
            text += f"\n[[campaign.position]]\nheading_deg = {h}\nrate_deg_s = {r}\n"
    scenario = tmp_path / "campaign.toml"
    scenario.write_text(text)
    cli("simulate", "--scenario", scenario, "--campaign", tmp_path / "c")
    manifest = tmp_path / "c" / "manifest.toml"
    by_cli, by_py = tmp_path / "cli.toml", tmp_path / "py.toml"
    expected = cli_json("calibrate", manifest, "--latitude-deg", 30, "--height-m", 50,
                        "--method", "optimal", "-o", by_cli)
    seen = []
    got = nf.calibrate(manifest, latitude_deg=30, height_m=50, methods=["optimal"], output=by_py,
                       progress=lambda d, t: seen.append((d, t)))
    assert without(got.to_dict(), ("calibration",)) == without(expected, ("calibration",))
    assert by_py.read_text() == by_cli.read_text()
    assert seen[-1] == (8, 8)
    # The calibration applies from Python as from the CLI.
    record, truth = nf.simulate(scenario, seed=5)
    path = tmp_path / "r.csv"
    record.write(path)
    sol = nf.solve(record, latitude_deg=30, height_m=50, calibration=by_py)
    assert sol.to_dict()["calibration"]["file"] == str(by_py)
    assert without(sol.to_dict(), ("calibration",)) == without(
        cli_json("solve", path, "--latitude-deg", 30, "--height-m", 50, "--calibration", by_py),
        ("calibration",))
