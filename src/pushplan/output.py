"""Writing output files safely: never over a user's file unless asked, never half-written.

Every file pushplan writes goes through :func:`write_atomic`: the content goes to a temporary
file in the same folder, which is then renamed into place, so an interrupted run leaves
either the old file or the new one, never a torn one.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path

from .errors import InputError, OutputExistsError

__all__ = ["check_parent_folder", "check_output_path", "json_text", "write_atomic", "write_with"]


def check_parent_folder(path: str | os.PathLike[str], *, field: str = "output") -> Path:
    """Check that the folder ``path`` lies in exists (pushplan creates no missing folders)."""
    p = Path(path)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(field, str(p), f"a path in an existing folder ({str(parent)!r} "
                         "does not exist)")
    return p


def check_output_path(path: str | os.PathLike[str], *, force: bool = False,
                      field: str = "output") -> Path:
    """Check that ``path`` may be written: its folder exists, and it is new or ``force``."""
    p = check_parent_folder(path, field=field)
    if p.is_dir():
        raise InputError(field, str(p), "a file path, not a folder")
    if p.exists() and not force:
        raise OutputExistsError(str(p), field)
    return p


def write_with(path: str | os.PathLike[str], writer: Callable[[Path], None], *,
               force: bool = False, field: str = "output") -> Path:
    """Call ``writer(tmp_path)`` and rename the temporary file to ``path`` atomically.

    If the writer fails (or is interrupted) the temporary file is removed and ``path`` is
    left as it was; an operating-system error (disk full, read-only) becomes
    :class:`InputError` naming ``field``.
    """
    p = check_output_path(path, force=force, field=field)
    parent = p.parent if str(p.parent) else Path(".")
    import tempfile  # only when writing (start-up time)

    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=p.suffix or ".tmp", dir=parent)
    except OSError as exc:
        raise InputError(field, str(p), f"a path that can be written ({exc.strerror})") \
            from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        # mkstemp makes the file private (0600); give it the mode a plain open() would.
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp_path, 0o666 & ~mask)
        writer(tmp_path)
        os.replace(tmp_path, p)
    except OSError as exc:  # disk full, a read-only file system, ...: one line, no trace
        tmp_path.unlink(missing_ok=True)
        raise InputError(field, str(p), "a path that can be written "
                         f"({exc.strerror or exc})") from None
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return p


def write_atomic(path: str | os.PathLike[str], data: str | bytes, *, force: bool = False,
                 field: str = "output") -> Path:
    """Write ``data`` to ``path`` atomically (refusing to overwrite unless ``force``)."""
    payload = data.encode("utf-8") if isinstance(data, str) else data

    def _write(tmp: Path) -> None:
        with open(tmp, "wb") as fh:
            fh.write(payload)
            fh.flush()
            os.fsync(fh.fileno())

    return write_with(path, _write, force=force, field=field)


_COMPACT = json.JSONEncoder(allow_nan=False, separators=(", ", ": "))


def json_text(value: object, indent: int = 2) -> str:
    """``value`` (plain JSON types) as the text of a JSON file, ending in a newline.

    Objects are indented by ``indent`` spaces per level; a list of scalars stays on one line,
    and a list that holds objects or lists has one item per line, each item on its line.
    ``json.dumps(indent=...)`` gives the same value, but through the pure-Python encoder: 10×
    slower on the 10^4 corner rankings of a fine outline's plan. NaN and ±inf are refused
    (``ValueError``), as with ``allow_nan=False``.
    """
    enc = _COMPACT.encode

    def block(v: object, depth: int) -> str:
        pad, end = " " * (indent * (depth + 1)), " " * (indent * depth)
        if isinstance(v, dict) and v:
            rows = [f"{pad}{enc(str(k))}: {block(x, depth + 1)}" for k, x in v.items()]
            return "{\n" + ",\n".join(rows) + "\n" + end + "}"
        if isinstance(v, (list, tuple)) and any(isinstance(x, (dict, list, tuple)) for x in v):
            return "[\n" + ",\n".join(pad + enc(x) for x in v) + "\n" + end + "]"
        return enc(v)

    return block(value, 0) + "\n"
