"""Shared helpers: the CLI binary beside the Python package, and the peers."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parents[2]


def require_external() -> bool:
    """CI (ROUGHCONTACT_REQUIRE_EXTERNAL=1) makes a skip for a missing peer a failure."""
    return os.environ.get("ROUGHCONTACT_REQUIRE_EXTERNAL") == "1"


def skip(what: str) -> None:
    """Skip with a notice naming what is missing, or fail under ROUGHCONTACT_REQUIRE_EXTERNAL=1."""
    if require_external():
        pytest.fail(f"{what} is required (ROUGHCONTACT_REQUIRE_EXTERNAL=1)")
    print(f"skipped: {what} not installed")
    pytest.skip(f"{what} not installed")


def cli_binary() -> Path:
    """$ROUGHCONTACT_BIN, else the debug build of this repository."""
    b = Path(os.environ.get("ROUGHCONTACT_BIN", REPO / "target" / "debug" / "roughcontact"))
    if not b.exists():
        skip(f"the roughcontact binary ({b}; `cargo build` builds it)")
    return b


def cli_json(*args: str, cwd: Path) -> Any:
    """Run the CLI with --json and return its JSON output."""
    r = subprocess.run([str(cli_binary()), *args, "--json"], cwd=cwd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)
