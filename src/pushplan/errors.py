"""Exceptions of pushplan.

One root, :class:`PushplanError`, with narrow subclasses that also subclass the matching
built-in exception, so ``except ValueError`` keeps working for callers who do not know
pushplan's own types.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "PushplanError",
    "InputError",
    "FileFormatError",
    "OutputExistsError",
    "MissingExtraError",
    "HookNotRegisteredError",
]


#: The longest field name and expectation an :class:`InputError` message shows (the value
#: is cut at 80 characters): a message stays under 1 kB whatever the input's size.
MAX_FIELD = 200
MAX_EXPECTED = 600


class PushplanError(Exception):
    """Root of every exception that pushplan raises on purpose."""


class InputError(PushplanError, ValueError):
    """A value given by the user is not what was expected.

    The message is one line: ``<field>: expected <expected>, got <value>``.

    Parameters
    ----------
    field : str
        Name of the option, argument or file field that is wrong.
    value : object
        The value that came.
    expected : str
        What was expected, in words.
    """

    def __init__(self, field: str, value: Any, expected: str) -> None:
        self.field = field
        self.value = value
        self.expected = expected
        shown = repr(value) if not isinstance(value, str) else repr(value)
        if len(shown) > 80:
            shown = shown[:77] + "..."
        if len(field) > MAX_FIELD:
            field = field[:MAX_FIELD - 3] + "..."
        told = expected if len(expected) <= MAX_EXPECTED else \
            expected[:MAX_EXPECTED - 3] + "..."
        super().__init__(f"{field}: expected {told}, got {shown}")


class FileFormatError(InputError):
    """A part, tool or plan file cannot be read or does not validate.

    The message names the file, the field (a dotted path inside the file) and what was
    expected.
    """

    def __init__(self, path: str, field: str, value: Any, expected: str) -> None:
        self.path = path
        super().__init__(f"{path}: {field}" if field else path, value, expected)


class OutputExistsError(PushplanError, FileExistsError):
    """An output file exists already and overwriting it was not asked for."""

    def __init__(self, path: str, field: str | None = None) -> None:
        self.path = path
        self.field = field
        where = f"{field}: {path}" if field else path
        super().__init__(f"{where}: output file exists already; pass --force to overwrite it")


class MissingExtraError(PushplanError, ImportError):
    """An optional dependency (an extra such as ``plot`` or ``sim``) is not installed."""

    def __init__(self, extra: str, package: str) -> None:
        self.extra = extra
        self.package = package
        super().__init__(
            f"this needs the optional package {package!r}; install it with "
            f"pip install 'pushplan[{extra}]'"
        )


class HookNotRegisteredError(PushplanError, TypeError):
    """A display hook (``.plot()``, ``_repr_png_``, ``_repr_html_``) was called for a type
    that no presentation module registered (:mod:`pushplan._display`)."""

    def __init__(self, hook: str, kind: type) -> None:
        self.hook, self.kind = hook, kind
        super().__init__(f"{hook}: no implementation is registered for {kind.__module__}."
                         f"{kind.__qualname__}; a presentation module registers one with "
                         f"pushplan._display.{hook}.register")
