"""The explorer's Dash app: the page's layout and callbacks put together on one app that
serves its scripts itself and loads nothing from the network (:func:`create_app`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .callbacks import register_callbacks
from .layout import _CSS, page_layout
from .settings import _dash
from .state import Explorer


def create_app(explorer: Explorer, *, pose: Sequence[float] = (200.0, 100.0, 10.0),
               uncertainty: Sequence[float] = (2.0, 2.0, 5.0),
               target_deg: float | None = 0.0) -> Any:
    """The Dash app of the page for ``explorer``'s files (mm and degrees).

    Made in three steps: the app with the page's style, its layout
    (:func:`pushplan.explore.layout.page_layout`: the first part and tool selected, the
    given start values) and its callbacks
    (:func:`pushplan.explore.callbacks.register_callbacks`).
    """
    dash = _dash()
    app = dash.Dash(__name__, serve_locally=True, title="pushplan explore",
                    update_title=None, assets_ignore=".*")
    app.index_string = app.index_string.replace("{%css%}", "{%css%}<style>" + _CSS + "</style>")
    app.layout = page_layout(explorer, pose, uncertainty, target_deg)
    register_callbacks(app, explorer)
    return app
