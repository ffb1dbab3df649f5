"""What every figure module shares: matplotlib loaded lazily, a fresh Axes, figure files
checked before drawing and written atomically, PNG bytes for notebooks and reports.

matplotlib is imported only inside these functions (through :func:`pyplot`), so importing
the plotting modules does not load it.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ..errors import InputError, MissingExtraError

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def pyplot() -> Any:
    """matplotlib.pyplot with the non-interactive Agg backend, or MissingExtraError."""
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingExtraError("plot", "matplotlib") from None
    return plt


def _axes(ax: Any) -> Axes:
    """``ax``, or a new figure's Axes where it is None."""
    if ax is None:
        plt = pyplot()
        _, ax = plt.subplots(figsize=(5, 4))
    return cast("Axes", ax)


def _xy(p: Any) -> tuple[float, float]:
    """A point as a pair of floats (for matplotlib's typed text/annotate)."""
    a = np.asarray(p, dtype=float)
    return float(a[0]), float(a[1])


def _circle(centre: Any, radius: float, color: str, *, fill: bool = True) -> Any:
    pyplot()
    from matplotlib.patches import Circle

    if fill:
        return Circle(_xy(centre), radius, color=color)
    return Circle(_xy(centre), radius, color=color, fill=False, lw=1.5)


def check_figure_path(path: str | os.PathLike[str], *, force: bool = False,
                      field: str = "--plot") -> str:
    """Check that a figure may be written to ``path`` before anything is drawn or written.

    The suffix must name a format matplotlib writes (none: PNG), the folder must exist and
    an existing file needs ``force``. Returns the format.
    """
    from ..output import check_output_path

    fmt = os.path.splitext(str(path))[1].lstrip(".").lower() or "png"
    pyplot()
    from matplotlib.backend_bases import FigureCanvasBase

    known = FigureCanvasBase.get_supported_filetypes()
    if fmt not in known:
        raise InputError(field, str(path), "a figure file ending in ." + ", .".join(
            sorted(known)))
    check_output_path(path, force=force, field=field)
    return fmt


def save_figure(fig: Any, path: str | os.PathLike[str], *, force: bool = False,
                field: str = "--plot", dpi: int = 120) -> None:
    """Save a Figure atomically; the format follows the file's suffix (default PNG)."""
    from ..output import write_with

    try:
        fmt = check_figure_path(path, force=force, field=field)
    except BaseException:
        pyplot().close(fig)
        raise

    def _w(tmp: Any) -> None:
        fig.savefig(tmp, format=fmt, dpi=dpi)

    try:
        write_with(path, _w, force=force, field=field)
    finally:
        pyplot().close(fig)


def figure_png(fig: Any, *, dpi: int = 100) -> bytes:
    """A Figure as PNG bytes (the Figure is closed)."""
    import io

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi)
    finally:
        pyplot().close(fig)
    return buf.getvalue()


def repr_png(draw: Any) -> bytes | None:
    """PNG bytes of what ``draw()`` plots (a Figure or an Axes), for Jupyter's
    ``_repr_png_``; None when matplotlib is not installed (Jupyter then shows the text)."""
    try:
        pyplot()
    except MissingExtraError:
        return None
    out = draw()
    fig = out.figure if hasattr(out, "figure") and not hasattr(out, "savefig") else out
    return figure_png(fig)
