"""Shared fixtures: a seeded random generator, the example files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(19940601)


@pytest.fixture
def examples() -> Path:
    return EXAMPLES


@pytest.fixture(autouse=True, scope="session")
def _capture_cache(tmp_path_factory: pytest.TempPathFactory) -> None:
    """Capture sets computed by the tests are stored in one folder of this run, shared by
    its workers (and by the commands the tests start), never in the user's cache."""
    import os

    base = tmp_path_factory.getbasetemp()
    folder = (base.parent if base.name.startswith("popen-") else base) / "capture-cache"
    folder.mkdir(exist_ok=True)
    os.environ["PUSHPLAN_CACHE"] = str(folder)
