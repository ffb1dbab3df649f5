"""Fuzzing the part-file loader (and the tool-file loader) with hypothesis.

Three kinds of input, each bounded by ``max_examples`` (the whole module runs in about
20 s): raw bytes; a valid part file with bytes replaced, inserted and deleted; and
structured but wrong documents (every key of the format, wrong shapes, wrong types, NaN,
infinities, huge and tiny numbers, degenerate polygons, mass elements anywhere) written
as YAML and as JSON. The only exception allowed is the documented
:class:`~pushplan.errors.FileFormatError`, whose message is one line naming the file;
warnings are errors too (numpy's overflow warnings would reach the user's terminal).
Every test counts the inputs it ran and checks the count.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pushplan.errors import FileFormatError
from pushplan.io import PartSpec, ToolSpec, load_part_spec, load_tool
from tests.conftest import EXAMPLES

pytestmark = pytest.mark.filterwarnings("error")

RAW, MUTATED, STRUCTURED, TOOLS = 1500, 1500, 1500, 600
#: The same inputs on every run (a failure is reproducible); set PUSHPLAN_FUZZ_RANDOM=1 for
#: fresh ones (a longer search: raise the counts above as well).
DERANDOMIZE = not os.environ.get("PUSHPLAN_FUZZ_RANDOM")
VALID = (EXAMPLES / "parts" / "paper-alpha90-row5.yaml").read_bytes()


def _fuzz(loader: Any, path: Path, data: bytes) -> str:
    """Load ``data`` from ``path``: a result, or FileFormatError with a one-line message."""
    path.write_bytes(data)
    try:
        result = loader(path)
    except FileFormatError as exc:
        msg = str(exc)
        assert "\n" not in msg and msg.startswith(str(path)), msg
        return "error"
    assert isinstance(result, (PartSpec, ToolSpec))
    return "loaded"


def _run(n: int, strategy: st.SearchStrategy[Any], make: Any, loader: Any = load_part_spec,
         suffixes: tuple[str, ...] = (".yaml", ".json")) -> dict[str, int]:
    counts = {"error": 0, "loaded": 0}
    with tempfile.TemporaryDirectory() as tmp:
        paths = [Path(tmp) / f"part{s}" for s in suffixes]

        @settings(max_examples=n, deadline=None, database=None, derandomize=DERANDOMIZE,
                  suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
        @given(strategy, st.sampled_from(paths))
        def fuzz(value: Any, path: Path) -> None:
            counts[_fuzz(loader, path, make(value, path))] += 1

        fuzz()
    assert sum(counts.values()) >= n  # every generated input was run (and counted)
    return counts


def test_raw_bytes():
    counts = _run(RAW, st.binary(max_size=600), lambda b, _: b)
    assert counts["error"] >= RAW * 0.9


@st.composite
def mutations(draw: st.DrawFn) -> bytes:
    data = bytearray(VALID)
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, len(data)))
        op = draw(st.sampled_from(["replace", "insert", "delete"]))
        chunk = draw(st.binary(min_size=1, max_size=4))
        if op == "replace":
            data[i:i + len(chunk)] = chunk
        elif op == "insert":
            data[i:i] = chunk
        else:
            del data[i:i + len(chunk)]
    return bytes(data)


def test_mutated_valid_file():
    counts = _run(MUTATED, mutations(), lambda b, _: b, suffixes=(".yaml",))
    # Some mutations (in a comment, a digit of a coordinate) leave a valid file.
    assert counts["loaded"] > 0 and counts["error"] > 0


NUMBERS = st.one_of(
    st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-320, 1e-9, 1e9, 1e101, 1e300, math.inf, math.nan, 50.0]))
SCALARS = st.one_of(st.none(), st.booleans(), NUMBERS, st.text(max_size=8))
ANYTHING = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=6), inner, max_size=3)),
    max_leaves=12)
POINT = st.one_of(st.tuples(NUMBERS, NUMBERS).map(list), ANYTHING)
SMALL = st.sampled_from([0.0, 1.0, 5.0, 25.0, 40.0, 50.0, 1e-12, 49.999999])
SMALL_POINT = st.tuples(SMALL, SMALL).map(list)
OUTLINE = st.one_of(st.lists(SMALL_POINT, max_size=7), st.lists(POINT, max_size=5), ANYTHING)


def _maybe(key: str, value: st.SearchStrategy[Any]) -> st.SearchStrategy[dict[str, Any]]:
    return st.one_of(st.just({}), value.map(lambda v: {key: v}))


MASS = st.one_of(ANYTHING, st.fixed_dictionaries(
    {"body": st.one_of(st.fixed_dictionaries({"mass_g": NUMBERS}),
                       st.fixed_dictionaries({"areal_density_g_per_mm2": NUMBERS}), ANYTHING)},
    optional={
        "holes": st.lists(st.fixed_dictionaries(
            {"center_mm": st.one_of(SMALL_POINT, POINT), "radius_mm": st.one_of(SMALL, NUMBERS)}),
            max_size=3),
        "weights": st.lists(st.fixed_dictionaries(
            {"position_mm": st.one_of(SMALL_POINT, POINT), "mass_g": st.one_of(SMALL, NUMBERS)},
            optional={"radius_mm": st.one_of(SMALL, NUMBERS)}), max_size=3)}))
FIELDS = {
    "name": st.one_of(st.text(max_size=6), SCALARS),
    "outline_mm": OUTLINE,
    "com_mm": st.one_of(SMALL_POINT, POINT),
    "corner": st.one_of(st.integers(-2, 8), SCALARS),
    "schema_version": st.one_of(st.just(1), SCALARS),
    "mass": MASS,
}
BASE = {"name": "plate", "outline_mm": [[0, 0], [50, 0], [50, 40], [0, 40]],
        "com_mm": [25, 20]}


@st.composite
def documents(draw: st.DrawFn) -> Any:
    """A part document: anything (1 in 10); a valid one with one to three fields redrawn
    (so the deeper checks run: the polygon, the CoM, the mass elements); or the format's
    keys with arbitrary or near-miss values."""
    kind = draw(st.integers(0, 9))
    if kind == 0:
        return draw(ANYTHING)
    if kind <= 5:
        doc = dict(BASE)
        for key in draw(st.lists(st.sampled_from(sorted(FIELDS)), min_size=1, max_size=3,
                                 unique=True)):
            doc[key] = draw(FIELDS[key])
        if "mass" in doc and draw(st.booleans()):
            del doc["com_mm"]
        return doc
    doc = {}
    for key in sorted(FIELDS):
        doc.update(draw(_maybe(key, FIELDS[key])))
    doc.update(draw(_maybe(draw(st.text(max_size=5)), ANYTHING)))
    return doc


def _serialise(doc: Any, path: Path) -> bytes:
    if path.suffix == ".json":
        return json.dumps(doc).encode()  # NaN and Infinity as JavaScript writes them
    return yaml.safe_dump(doc, allow_unicode=True).encode()


def test_structured_but_wrong_documents():
    counts = _run(STRUCTURED, documents(), _serialise)
    assert counts["error"] > STRUCTURED // 2 and counts["loaded"] > 0


@st.composite
def tool_documents(draw: st.DrawFn) -> Any:
    doc: dict[str, Any] = {}
    for key, value in (("finger_n_mm", POINT), ("finger_m_mm", POINT), ("spread_mm", NUMBERS),
                       ("rotation_deg", NUMBERS), ("finger_radius_mm", NUMBERS),
                       ("mu_contact", NUMBERS), ("name", SCALARS)):
        doc.update(draw(_maybe(key, value)))
    return doc


#: Tool documents that must load (a quarter of the draws), so that the run checks both sides.
VALID_TOOLS = st.fixed_dictionaries({
    "finger_n_mm": st.tuples(st.floats(-80, -10), st.floats(-10, 10)).map(list),
    "finger_m_mm": st.tuples(st.floats(10, 80), st.floats(-10, 10)).map(list),
    "finger_radius_mm": st.floats(0, 2), "mu_contact": st.floats(0, 1)})


def test_tool_documents():
    docs = st.one_of(VALID_TOOLS, tool_documents(), tool_documents(), tool_documents())
    counts = _run(TOOLS, docs, _serialise, loader=load_tool)
    assert counts["error"] > 0 and counts["loaded"] > 0
