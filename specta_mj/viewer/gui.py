"""GUI pieces shared by playback and live mode: the unit status panel and the port choice."""

from __future__ import annotations

import contextlib
import html
import io
import socket

import numpy as np
import viser

from specta_mj.exceptions import ConfigError
from specta_mj.viewer.layout import lock_engaged
from specta_mj.viewer.recording import MODE_OF_LOCKS
from specta_mj.viewer.scene import CLUTCH_RGB, RATCHET_RGB

MODE_TEXT = {"L": "LOCKED", "C": "CHARGING", "D": "CONNECTED", "?": "FORBIDDEN"}


def _badge(label: str, engaged: bool, rgb: tuple[int, int, int]) -> str:
    color = "rgb({},{},{})".format(*rgb)
    style = (
        f"background:{color};color:white" if engaged else f"border:1px dashed {color};color:{color}"
    )
    state = "engaged" if engaged else "open"
    return (
        f'<span title="{label} {state}" style="{style};padding:0 4px;margin-right:3px;'
        f'border-radius:3px;font-size:0.8em">{label}</span>'
    )


def status_html(
    t_s: float,
    ct_names: tuple[str, ...],
    lock_state: np.ndarray,
    wind_fraction: np.ndarray,
    unit_names: tuple[str, ...],
    energy_J: np.ndarray,
) -> str:
    """HTML table: time, each CT unit's mode, lock badges and wind, every unit's energy.

    Badges use the scene's colours (clutches red, ratchet blue); an engaged lock is filled,
    an open one dashed. ``lambda`` is shown engaged when it holds the drum (lambda = 0).
    """
    rows = [f'<div id="specta-time" style="font-weight:bold">t = {t_s:.3f} s</div>']
    rows.append('<table style="width:100%;font-size:0.85em">')
    engaged = lock_engaged(lock_state)
    for i, name in enumerate(ct_names):
        mode = MODE_OF_LOCKS.get(tuple(int(x) for x in lock_state[i]), "?")
        badges = "".join(
            _badge(sym, bool(engaged[i, j]), rgb)
            for j, (sym, rgb) in enumerate(
                (("&psi;", CLUTCH_RGB), ("&lambda;", RATCHET_RGB), ("&gamma;", CLUTCH_RGB))
            )
        )
        rows.append(
            f"<tr><td>{html.escape(name)}</td><td>{MODE_TEXT[mode]}</td><td>{badges}</td>"
            f"<td>wind {100 * wind_fraction[i]:5.1f} %</td></tr>"
        )
    rows.append("</table>")
    energies = ", ".join(
        f"{html.escape(n)} {e:8.2f} J"
        for n, e in zip(unit_names, np.asarray(energy_J), strict=True)
    )
    rows.append(
        f'<div style="font-size:0.85em">E = {float(np.sum(energy_J)):.2f} J ({energies})</div>'
    )
    return "".join(rows)


def check_port(port: int) -> int:
    """Validate a TCP port number (0 lets the OS choose). Raises ConfigError."""
    if not isinstance(port, int) or not 0 <= port <= 65535:
        raise ConfigError("--port", port, "an integer in [0, 65535] (0: any free port)")
    return port


def check_host(host: str) -> str:
    """Require an address this machine can listen on (viser would retry it forever).

    Raises:
        ConfigError: names the host and what is allowed.
    """
    try:
        with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
            s.bind((host, 0))
    except (OSError, UnicodeError) as e:
        raise ConfigError(
            "--host", host, f"an address of this machine, e.g. 127.0.0.1 or 0.0.0.0 ({e})"
        ) from None
    return host


def start_server(port: int, host: str = "0.0.0.0") -> viser.ViserServer:
    """A viser server on ``port``, or on the next free port (printed) when it is in use.

    viser's own banner is swallowed: the CLI prints one line with the URL instead.
    """
    check_port(port)
    check_host(host)
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host=host, port=port, verbose=False)
    bound = server.get_port()
    if port != 0 and bound != port:
        print(f"specta view: port {port} is in use, using port {bound}", flush=True)
    return server


def server_url(server: viser.ViserServer) -> str:
    """The http URL to open (``localhost`` when bound to all interfaces)."""
    host = server.get_host()
    return f"http://{'localhost' if host in ('0.0.0.0', '') else host}:{server.get_port()}"
