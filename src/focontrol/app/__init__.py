"""focontrol.app: the interactive FOPID designer in the browser (extra ``[app]``).

Enter a plant as a model string or pick a case of the book, choose a
controller structure and either tune it (F-MIGO, the five-specification
design, FPI from margins, ITAE-optimal) or drag the sliders; the page shows
live Bode and Nichols charts (with M contours), set-point and load-step
responses, the exact margins, M_s and stability verdict, compares up to
three designs, and exports a design as JSON, a Python script or C code.

The page is built on Panel and Bokeh, served by Panel's Tornado server on
localhost; it holds no numerics of its own: :mod:`focontrol.app._designs`
calls the public library, and that module is importable (and tested)
without Panel. Start it with ``focontrol app`` or :func:`serve`.
"""

from __future__ import annotations

from typing import Any

__all__ = ["serve"]


def _panel() -> Any:
    try:
        import panel as pn
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise ImportError(
            "the focontrol designer needs the [app] extra: pip install 'focontrol[app]'"
        ) from exc
    return pn


def serve(
    port: int = 5006, address: str = "localhost", show: bool = True, *, threaded: bool = False
) -> Any:
    """Serve the FOPID designer on localhost.

    Parameters
    ----------
    port : int, optional
        TCP port (default 5006; 0 picks a free one).
    address : str, optional
        Address to listen on (default ``"localhost"``).
    show : bool, optional
        Open the page in the default browser (default True).
    threaded : bool, optional
        Run the server in a background thread and return it (for notebooks
        and tests) instead of blocking until it is stopped.

    Returns
    -------
    object
        None when the blocking server stops; the server thread object
        (with ``stop()``) when ``threaded`` is True.

    Raises
    ------
    ImportError
        If Panel/Bokeh (the ``[app]`` extra) are not installed.
    ValueError
        If ``port`` is not an integer in [0, 65535].

    References
    ----------
    Book Ch. 4-7 (FOPID design), §13.2 (the FOTF toolbox's viewer).
    """
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
        raise ValueError(f"port must be an integer in [0, 65535], got {port!r}")
    pn = _panel()
    from ._page import create_page

    pn.extension(notifications=False)
    server = pn.serve(
        {"/": create_page}, port=port, address=address, show=show, threaded=threaded,
        title="focontrol designer", websocket_origin=[f"{address}:{port}", f"127.0.0.1:{port}",
                                                      f"localhost:{port}"],
        start=True, verbose=False,
    )
    return server if threaded else None
