"""Shared fixtures: the release CLI the Python results are compared with."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def cli_path() -> str:
    path = os.environ.get("POROSLIDE_CLI") or str(ROOT / "target" / "release" / "poroslide")
    if not Path(path).exists():
        found = shutil.which("poroslide")
        if found is None:
            pytest.fail(
                "the poroslide CLI is needed to compare numbers: build it with "
                "`cargo build --release -p poroslide-cli` or set POROSLIDE_CLI"
            )
        path = found
    return path


@pytest.fixture(scope="session")
def cli():
    """Run the CLI: cli("steady", "--pe0", "6", "--json") -> stdout text."""
    path = cli_path()

    def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
        p = subprocess.run([path, *args], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"poroslide {' '.join(args)} failed ({p.returncode}): {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args: str):
        return json.loads(cli(*args, "--json").stdout)

    return run


@pytest.fixture(autouse=True)
def python_sigint_handler():
    """Python's own Ctrl-C handler during every test. A process started in the
    background by a shell (`cmd &`, nohup, some CI runners) inherits SIGINT as
    ignored, and Python then installs no handler: the tests that deliver SIGINT to
    check that long work stops with KeyboardInterrupt need the handler a terminal
    session has."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
