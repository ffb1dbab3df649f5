"""``python -m pushplan``: the same as the ``pushplan`` command."""

from .cli import main

raise SystemExit(main())
