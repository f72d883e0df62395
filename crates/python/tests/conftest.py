"""Shared helpers of the spamd pytest suite: the CLI binary the xval_cli_*
tests compare against, and a recursive comparison of records."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path
from typing import Any, List

import pytest

#: The repository root (crates/python/tests -> ../../..).
REPO = Path(__file__).resolve().parents[3]


def spamd_binary() -> Path:
    """The built `spamd` CLI: $SPAMD_BIN, else target/release/spamd (built by
    `cargo test --release --workspace`, which the test script runs first)."""
    path = Path(os.environ.get("SPAMD_BIN", REPO / "target" / "release" / "spamd"))
    if not path.is_file():
        pytest.fail(f"the spamd binary is not built at {path}: run `cargo build --release` or set SPAMD_BIN")
    return path


def cli_json(*args: str) -> Any:
    """`spamd ARGS --json`, parsed."""
    done = subprocess.run(
        [str(spamd_binary()), *args, "--json"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def assert_same_record(python: Any, cli: Any, rel: float, path: str = "$") -> None:
    """Every key and value of the CLI's record in the Python one: numbers to
    `rel` relative (absolute `rel` near zero), everything else equal."""
    if isinstance(cli, dict):
        assert isinstance(python, dict), path
        assert sorted(python) == sorted(cli), f"{path}: keys differ"
        for k in cli:
            assert_same_record(python[k], cli[k], rel, f"{path}.{k}")
    elif isinstance(cli, list):
        assert isinstance(python, list) and len(python) == len(cli), path
        for i, (p, c) in enumerate(zip(python, cli)):
            assert_same_record(p, c, rel, f"{path}[{i}]")
    elif isinstance(cli, bool) or cli is None or isinstance(cli, str):
        assert python == cli, f"{path}: {python!r} != {cli!r}"
    else:
        assert isinstance(python, (int, float)), path
        assert math.isclose(python, cli, rel_tol=rel, abs_tol=rel), f"{path}: {python!r} != {cli!r}"
