"""What the tests share: the repository's paths and the CLI, to hold the package's answers to."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
VECTORS = ROOT / "vectors"
PAPER = ROOT / "scenarios" / "paper.toml"


def cli_command():
    """The `northfinder` binary: $NORTHFINDER_BIN (CI points it at the release build), or cargo."""
    binary = os.environ.get("NORTHFINDER_BIN")
    if binary:
        return [binary]
    return ["cargo", "run", "--quiet", "--release", "--manifest-path", str(ROOT / "Cargo.toml"),
            "--bin", "northfinder", "--"]


def cli(*args, check=True):
    """Runs the CLI; gives its completed process (stdout, stderr as text)."""
    done = subprocess.run(cli_command() + [str(a) for a in args], capture_output=True, text=True,
                          cwd=ROOT)
    if check and done.returncode != 0:
        raise AssertionError(f"northfinder {' '.join(map(str, args))} failed: {done.stderr}")
    return done


def cli_json(*args):
    """The CLI's `--json` answer, parsed (floats exactly as printed: shortest round-trip)."""
    return json.loads(cli(*args, "--json").stdout)


def cli_error(*args):
    """The CLI's refusal: its message without the `northfinder: error: ` prefix."""
    done = cli(*args, check=False)
    assert done.returncode != 0, f"northfinder {' '.join(map(str, args))} did not refuse"
    lines = [line for line in done.stderr.splitlines() if line.startswith("northfinder: error: ")]
    assert lines, done.stderr
    return lines[-1][len("northfinder: error: "):]


@pytest.fixture(scope="session")
def vectors():
    return json.loads((VECTORS / "vectors.json").read_text())
