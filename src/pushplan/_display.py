"""The display hooks of pushplan's results: ``.plot()``, ``_repr_png_`` and ``_repr_html_``.

A result class of a lower layer (the mechanics, the planner, the simulation) keeps the
methods users call and delegates each to one of the functions here; the presentation layer
(:mod:`pushplan.plotting`, :mod:`pushplan.report`) registers the implementation for each
type (:func:`functools.singledispatch`). So no module imports one of a higher layer, not
even lazily (``docs/architecture.md``).

The package façade adds a loader (:func:`add_loader`) that registers the presentation
modules' implementations; the first hook that finds none for its type runs it, so neither
``import pushplan`` nor a hook that is never called loads the presentation layer. A hook
still without an implementation raises :class:`~pushplan.errors.HookNotRegisteredError`.

Examples
--------
>>> from pushplan import _display
>>> class Result:
...     pass
>>> _ = _display.repr_html.register(Result, lambda r: "<p>a result</p>")
>>> _display.repr_html(Result())
'<p>a result</p>'
"""

from __future__ import annotations

from collections.abc import Callable
from functools import singledispatch
from typing import Any

from .errors import HookNotRegisteredError

__all__ = ["plot", "repr_png", "repr_html", "add_loader"]

_loaders: list[Callable[[], object]] = []


def add_loader(load: Callable[[], object]) -> None:
    """Have ``load()`` run once, before the first hook call that finds no implementation."""
    _loaders.append(load)


def _unregistered(hook: Callable[..., Any], obj: Any, *args: Any, **kwargs: Any) -> Any:
    if _loaders:
        pending = list(_loaders)
        _loaders.clear()
        for load in pending:
            load()
        return hook(obj, *args, **kwargs)
    raise HookNotRegisteredError(hook.__name__, type(obj))


@singledispatch
def plot(obj: Any, *args: Any, **kwargs: Any) -> Any:
    """Draw ``obj`` (its ``.plot(...)``); returns what the registered function returns."""
    return _unregistered(plot, obj, *args, **kwargs)


@singledispatch
def repr_png(obj: Any) -> bytes | None:
    """PNG bytes of ``obj`` for Jupyter's ``_repr_png_`` (None: Jupyter shows the text)."""
    return _unregistered(repr_png, obj)  # type: ignore[no-any-return]


@singledispatch
def repr_html(obj: Any) -> str:
    """HTML of ``obj`` for Jupyter's ``_repr_html_``."""
    return _unregistered(repr_html, obj)  # type: ignore[no-any-return]
