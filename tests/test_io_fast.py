"""The file loaders' fast path against the pydantic models it stands in for.

``pushplan.io`` accepts plainly valid part and tool documents with a plain-Python check and
hands everything else to the pydantic models (which decide and word the error). The fast
path is only correct if it accepts nothing the models refuse and builds the values the
models build. Checked here on the example files and on documents derived from valid seeds
by random mutations (keys removed, added or renamed; values replaced by wrong types, NaN,
infinities, booleans, boundary numbers, wrong shapes, nested mappings), 2,000 per run:

* whenever the fast path accepts, the models accept with equal values;
* whenever the models accept a document built from the values a YAML or JSON file can hold,
  the fast path accepts it too (otherwise it would not be a fast path), except documents
  holding an integer of 2**53 or more, which the fast path leaves to the models (a float
  does not hold it exactly).
"""

from __future__ import annotations

import copy
import math
from types import SimpleNamespace
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from pushplan.io import _FAST, _NO, _models, read_document
from pushplan.mechanics.stage2 import MU_CONTACT_MAX
from tests.conftest import EXAMPLES

PART_SEEDS: list[dict[str, Any]] = [
    {"name": "square", "outline_mm": [[0, 0], [100, 0], [100, 80], [0, 80]],
     "com_mm": [39.6, 30.2]},
    {"name": "massive", "outline_mm": [[0, 0], [100, 0.5], [100, 80], [0, 80]],
     "mass": {"body": {"areal_density_g_per_mm2": 0.00714},
              "holes": [{"center_mm": [30, 20], "radius_mm": 5}],
              "weights": [{"position_mm": [30, 20], "mass_g": 50, "radius_mm": 5}]},
     "corner": 1, "schema_version": 1},
    {"name": "by mass", "outline_mm": [[0, 0], [60, 0], [0, 50.0]],
     "mass": {"body": {"mass_g": 57.1}, "weights": [{"position_mm": [5, 5], "mass_g": 1}]}},
]
TOOL_SEEDS: list[dict[str, Any]] = [
    {"name": "paper", "finger_n_mm": [-28.5, -2.5], "finger_m_mm": [29.4, -2.5],
     "finger_radius_mm": 0, "mu_contact": 0.3},
    {"spread_mm": 57.9, "rotation_deg": -10, "finger_radius_mm": 2.5,
     "mu_contact": MU_CONTACT_MAX, "schema_version": 1},
    {"finger_n_mm": [-20, 0], "finger_m_mm": [20, 0]},
]

#: Values a YAML or JSON document can hold, chosen at the models' bounds and types.
SCALARS = [0, 1, -1, 2, 0.0, -0.0, 1e-12, -1e-12, 0.3, 5, 57.9, MU_CONTACT_MAX,
           MU_CONTACT_MAX + 1e-9, 1e300, -1e300, 2 ** 53 + 1, 2 ** 70, True, False, None, "",
           "x", "1.5", math.nan, math.inf, -math.inf]
NUMBERS = [v for v in SCALARS if type(v) in (int, float) and math.isfinite(v)]
KEYS = sorted({k for seeds in (PART_SEEDS, TOOL_SEEDS) for s in seeds for k in s}
              | {"body", "holes", "weights", "center_mm", "radius_mm", "position_mm", "mass_g",
                 "areal_density_g_per_mm2", "spread_mm", "rotation_deg", "bogus"})


def _values() -> st.SearchStrategy[Any]:
    pairs = st.lists(st.sampled_from(SCALARS), min_size=0, max_size=3)
    return st.one_of(st.sampled_from(SCALARS), pairs, st.lists(pairs, max_size=4),
                     st.just({}), st.just([]),
                     st.dictionaries(st.sampled_from(KEYS), st.sampled_from(SCALARS),
                                     max_size=2))


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every place in a document (a key of a mapping or an index of a list)."""
    out = []
    items = doc.items() if isinstance(doc, dict) else enumerate(doc) \
        if isinstance(doc, list) else ()
    for k, v in items:
        out.append(prefix + (k,))
        out.extend(_paths(v, prefix + (k,)))
    return out


@st.composite
def mutated(draw: st.DrawFn, seeds: list[dict[str, Any]]) -> dict[str, Any]:
    doc = copy.deepcopy(draw(st.sampled_from(seeds)))
    for _ in range(draw(st.integers(0, 2))):
        paths = _paths(doc)
        if not paths:
            break
        where = draw(st.sampled_from(paths))
        parent = doc
        for k in where[:-1]:
            parent = parent[k]
        action = draw(st.sampled_from(["number", "number", "replace", "delete", "add"]))
        if action == "number":  # often still valid: probes the bounds
            parent[where[-1]] = draw(st.sampled_from(NUMBERS))
        elif action == "replace":
            parent[where[-1]] = draw(_values())
        elif action == "delete":
            del parent[where[-1]]
        elif isinstance(parent, dict):
            parent[draw(st.sampled_from(KEYS))] = draw(_values())
        else:
            parent.append(draw(_values()))
    return doc


def _plain(value: Any) -> Any:
    """A fast-path namespace or a pydantic model as nested dicts, lists and tuples."""
    if isinstance(value, SimpleNamespace):
        return {k: _plain(v) for k, v in vars(value).items()}
    if hasattr(value, "model_dump"):
        return _plain(value.model_dump())
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_plain(v) for v in value)
    return value


def _huge_int(doc: Any) -> bool:
    if isinstance(doc, dict):
        return any(_huge_int(v) for v in doc.values())
    if isinstance(doc, list):
        return any(_huge_int(v) for v in doc)
    return type(doc) is int and abs(doc) >= 2 ** 53


def _compare(model: str, doc: Any) -> tuple[bool, bool]:
    fast = _FAST[model](doc)
    try:
        slow = _models()[model].model_validate(doc)
    except ValidationError:
        slow = None
    if fast is not _NO:
        assert slow is not None, f"the fast path accepts what the {model} model refuses: {doc}"
        assert _plain(fast) == _plain(slow), doc
    return fast is not _NO, slow is not None


SETTINGS = settings(max_examples=1000, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.parametrize("path", sorted((EXAMPLES / "parts").glob("*.yaml"))
                         + sorted((EXAMPLES / "tools").glob("*")), ids=lambda p: p.name)
def test_every_example_file_takes_the_fast_path(path):
    model = "PartFile" if path.parent.name == "parts" else "ToolFile"
    fast, slow = _compare(model, read_document(path))
    assert fast and slow


@SETTINGS
@given(mutated(PART_SEEDS))
def test_part_documents_fast_path_agrees_with_the_model(doc):
    fast, slow = _compare("PartFile", doc)
    assert fast == slow or _huge_int(doc), f"the model accepts, the fast path does not: {doc}"


@SETTINGS
@given(mutated(TOOL_SEEDS))
def test_tool_documents_fast_path_agrees_with_the_model(doc):
    fast, slow = _compare("ToolFile", doc)
    assert fast == slow or _huge_int(doc), f"the model accepts, the fast path does not: {doc}"
