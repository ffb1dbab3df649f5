"""The explorer's server: the Dash app served on 127.0.0.1 until Ctrl-C (:func:`serve`).

It serves with socketserver's loop, not werkzeug's: werkzeug's ``serve_forever`` swallows
``KeyboardInterrupt``, and the command line exits with status 130 on a Ctrl-C only when it
propagates.
"""

from __future__ import annotations

import socket
import socketserver
import threading
from typing import Any, TextIO

from ..errors import InputError
from .settings import HOST


def serve(app: Any, port: int, *, stream: TextIO | None = None,
          ready: threading.Event | None = None) -> None:
    """Serve ``app`` on http://127.0.0.1:``port``/ until interrupted (Ctrl-C).

    The address is printed to ``stream`` once the socket is bound (a port in use is an
    :class:`InputError` naming ``--port``); request logging is off. ``KeyboardInterrupt``
    closes the socket and propagates (the command line then exits with status 130).
    """
    import logging
    import sys

    from werkzeug.serving import make_server

    logging.getLogger("werkzeug").setLevel(logging.ERROR)
    # werkzeug reports a port in use on stderr and exits; one line naming --port instead.
    with socket.socket() as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((HOST, port))
        except OSError as exc:
            raise InputError("--port", port, f"a free port ({exc.strerror})") from None
    server = make_server(HOST, port, app.server, threaded=True)
    out = stream if stream is not None else sys.stdout
    out.write(f"pushplan explore: http://{HOST}:{server.port}/ (Ctrl-C stops it)\n")
    out.flush()
    if ready is not None:
        ready.set()
    try:
        # socketserver's loop, not werkzeug's: werkzeug's serve_forever swallows
        # KeyboardInterrupt, so a Ctrl-C during serving would exit with status 0.
        socketserver.BaseServer.serve_forever(server)
    finally:
        server.server_close()
