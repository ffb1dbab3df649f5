"""The house redesign keeps behaviour: every example plan, Table I row and figure number
equals, to 1e-9, the files written by ``tests/golden.py`` before the redesign and committed
in ``tests/data/golden/``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.golden import names, produce

GOLDEN = Path(__file__).parent / "data" / "golden"
TOLERANCE = 1e-9
IGNORED = {"pushplan_version"}  # the release, not behaviour


def differences(old, new, where="$"):
    """Every place where ``new`` differs from ``old`` (numbers to 1e-9, relative past 1)."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in sorted(set(old) | set(new)):
            if key in IGNORED:
                continue
            if key not in old or key not in new:
                out.append(f"{where}.{key}: only in {'new' if key in new else 'old'}")
            else:
                out += differences(old[key], new[key], f"{where}.{key}")
        return out
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{where}: {len(old)} items, now {len(new)}"]
        pairs = enumerate(zip(old, new, strict=True))
        return [d for i, (a, b) in pairs for d in differences(a, b, f"{where}[{i}]")]
    numbers = (int, float)
    if (isinstance(old, numbers) and isinstance(new, numbers)
            and not isinstance(old, bool) and not isinstance(new, bool)):
        if abs(old - new) <= TOLERANCE * max(1.0, abs(old), abs(new)):
            return []
        return [f"{where}: {old!r}, now {new!r}"]
    return [] if old == new else [f"{where}: {old!r}, now {new!r}"]


def test_differences_sees_a_change():
    assert differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 + 1e-12]}) == []
    assert differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 + 1e-6]}) == ["$.a[1]: 2.0, now 2.000001"]
    assert differences({"a": 1}, {"b": 1}) == ["$.a: only in old", "$.b: only in new"]


@pytest.mark.parametrize("name", names())
def test_output_unchanged(name, tmp_path):
    produce(name, tmp_path)
    files = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*.json"))
    expected = ([Path("figures") / p.name for p in sorted((GOLDEN / "figures").glob("*.json"))]
                if name == "figures" else [Path(f"{name}.json")])
    assert files == expected
    for rel in files:
        old = json.loads((GOLDEN / rel).read_text())
        new = json.loads((tmp_path / rel).read_text())
        found = differences(old, new)
        assert not found, f"{rel}: " + "; ".join(found[:10])
