"""``python -m pushplan``: the same as the ``pushplan`` command."""

from .cli import entry

entry()
