"""``output.json_text``: the JSON files pushplan writes, against the standard library's encoder."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pushplan.output import json_text


def _random_value(rng: np.random.Generator, depth: int) -> object:
    kind = int(rng.integers(0, 8 if depth < 4 else 5))
    if kind == 0:
        return float(rng.normal() * 10.0 ** int(rng.integers(-5, 6)))
    if kind == 1:
        return int(rng.integers(-10**6, 10**6))
    if kind == 2:
        return str(rng.choice(["ok", "ϑ_f", "a \"quoted\" word", "", "line\nbreak", "}, {"]))
    if kind == 3:
        return bool(rng.integers(0, 2))
    if kind == 4:
        return None
    n = int(rng.integers(0, 6))
    if kind == 5:
        return [_random_value(rng, depth + 1) for _ in range(n)]
    if kind == 6:
        return [float(x) for x in rng.normal(size=n)]  # a list of scalars
    return {f"key{i}": _random_value(rng, depth + 1) for i in range(n)}


@pytest.mark.parametrize("seed", range(40))
def test_the_same_value_as_the_standard_encoder(seed):
    rng = np.random.default_rng(seed)
    value = {f"k{i}": _random_value(rng, 0) for i in range(int(rng.integers(0, 8)))}
    text = json_text(value)
    assert text.endswith("\n")
    assert json.loads(text) == json.loads(json.dumps(value))


def test_layout_one_item_per_line_and_scalar_lists_inline():
    value = {"tool_start_mm": [1.5, -2.0], "corners": [{"i": k, "alpha": 90.0} for k in range(5)],
             "pose": {"x_mm": 1.0, "y_mm": 2.0}, "empty": {}, "none": []}
    lines = json_text(value).splitlines()
    assert '  "tool_start_mm": [1.5, -2.0],' in lines
    assert sum(line.strip().startswith('{"i": ') for line in lines) == 5  # a line per item
    assert '    "x_mm": 1.0,' in lines  # objects indented two spaces per level
    assert '  "empty": {},' in lines and '  "none": []' in lines


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nan_and_infinity_are_refused_as_with_allow_nan_false(bad):
    with pytest.raises(ValueError):
        json.dumps({"x": [bad]}, allow_nan=False)
    with pytest.raises(ValueError):
        json_text({"x": [bad]})
