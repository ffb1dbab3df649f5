"""The house redesign keeps behaviour: every example plan, Table I row and figure number
equals, to 1e-9, the files written by ``tests/golden.py`` before the redesign and committed
in ``tests/data/golden/``.

Numbers read from simulations are reproducible only to the rounding of the numerical
libraries: installed afresh on 2026-12-21 (numpy 2.4.6, scipy 1.17.1), the worst errors of
the checks of five friction plans moved by up to 0.025° (0.3 %), one settle distance by
8e-6 and a wiggled push's final orientation by 3e-6 relative, every verdict the same. Those
numbers (a plan's ``verified`` block, and the simulated Figs. 4b, 13 and 14) are compared to
``SIMULATED_TOLERANCE`` (relative past 1); everything else, booleans and strings exactly.

On a machine of another kind (an AMD EPYC without AVX-512, 2026-12-23; its numpy gives the
C library's float64 sin, cos and exp, where numpy has other code for AVX-512) the same
revision's checks of friction plans (μ_c = 0.3) moved further, as their stick-slip pushes
amplify differences in the last bit: the worst errors of four of them by 2–16 %, and the
check of the paper's α = 60° row 1 with the paper tool refused its plan, one of its 440
pushes (on the disc of 25 % of L) jamming between both fingers at the simulator's shortest
step. The outputs of that kind of machine are kept in ``variants/``; an output passes if it
equals the main one or its variant.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.golden import names, produce

GOLDEN = Path(__file__).parent / "data" / "golden"
TOLERANCE = 1e-9
SIMULATED_TOLERANCE = 1e-2
#: The figures drawn from simulated pushes.
SIMULATED_FIGURES = {"fig04b-capture-tiers.json", "fig13-simple-push.json",
                     "fig14-wiggle-push.json"}
IGNORED = {"pushplan_version"}  # the release, not behaviour


def differences(old, new, where="$", tolerance=TOLERANCE):
    """Every place where ``new`` differs from ``old`` (numbers to ``tolerance``, relative
    past 1; below a ``verified`` key to ``SIMULATED_TOLERANCE``)."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in sorted(set(old) | set(new)):
            if key in IGNORED:
                continue
            if key not in old or key not in new:
                out.append(f"{where}.{key}: only in {'new' if key in new else 'old'}")
            else:
                tol = SIMULATED_TOLERANCE if key == "verified" else tolerance
                out += differences(old[key], new[key], f"{where}.{key}", tol)
        return out
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{where}: {len(old)} items, now {len(new)}"]
        pairs = enumerate(zip(old, new, strict=True))
        return [d for i, (a, b) in pairs
                for d in differences(a, b, f"{where}[{i}]", tolerance)]
    numbers = (int, float)
    if (isinstance(old, numbers) and isinstance(new, numbers)
            and not isinstance(old, bool) and not isinstance(new, bool)):
        if abs(old - new) <= tolerance * max(1.0, abs(old), abs(new)):
            return []
        return [f"{where}: {old!r}, now {new!r}"]
    return [] if old == new else [f"{where}: {old!r}, now {new!r}"]


def test_differences_sees_a_change():
    assert differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 + 1e-12]}) == []
    assert differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 + 1e-6]}) == ["$.a[1]: 2.0, now 2.000001"]
    assert differences({"a": 1}, {"b": 1}) == ["$.a: only in old", "$.b: only in new"]
    # Simulated numbers to 1 %; a verdict below them still exactly.
    assert differences({"verified": {"worst": 9.433}}, {"verified": {"worst": 9.409}}) == []
    assert differences({"verified": {"worst": 9.4}}, {"verified": {"worst": 9.6}}) == [
        "$.verified.worst: 9.4, now 9.6"]
    assert differences({"verified": {"ok": True}}, {"verified": {"ok": False}}) == [
        "$.verified.ok: True, now False"]


@pytest.mark.parametrize("name", names())
def test_output_unchanged(name, tmp_path):
    produce(name, tmp_path)
    files = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*.json"))
    expected = ([Path("figures") / p.name for p in sorted((GOLDEN / "figures").glob("*.json"))]
                if name == "figures" else [Path(f"{name}.json")])
    assert files == expected
    for rel in files:
        new = json.loads((tmp_path / rel).read_text())
        tol = SIMULATED_TOLERANCE if rel.name in SIMULATED_FIGURES else TOLERANCE
        found = differences(json.loads((GOLDEN / rel).read_text()), new, tolerance=tol)
        variant = GOLDEN / "variants" / rel
        if found and variant.exists() and \
                not differences(json.loads(variant.read_text()), new, tolerance=tol):
            found = []
        assert not found, f"{rel}: " + "; ".join(found[:10])


def test_variants_are_of_simulated_checks_only():
    # A variant differs from its main output only in what the check in the simulator
    # decides: its verified block, and the status and warning it gives.
    for variant in sorted((GOLDEN / "variants").glob("*.json")):
        found = differences(json.loads((GOLDEN / variant.name).read_text()),
                            json.loads(variant.read_text()))
        assert found
        for where in found:
            assert ".verified" in where or where.split(":")[0] in (
                "$.status", "$.plan.status", "$.warnings", "$.plan.warnings"), where
