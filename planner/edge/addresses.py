"""The address of a Dask scheduler (`--scheduler` of mmpr-plan and mmpr-analyze), checked
before anything connects: `scheduler_address`. Imports nothing heavy (not distributed).

Accepted: ``tcp://HOST:PORT`` or ``HOST:PORT`` (Dask's default protocol, tcp), HOST a name,
an IPv4 address or a bracketed IPv6 one ``[::1]``, PORT 1 to 65535. Refused, each with a
ValueError saying why: an empty address, a missing or bad port, a path after the port, other
protocols (``http://``, ``ucx://``, ``ws://``; ``tls://`` needs certificates, which these
commands have no options for) and ``inproc://`` unless it names an in-process scheduler
running in this very process (a test's `distributed.LocalCluster(processes=False)`): such an
address means nothing to another process.
"""

from __future__ import annotations

import argparse
import re
import sys

__all__ = ["scheduler_address", "scheduler_argument"]

_HOST = re.compile(r"(?:[A-Za-z0-9](?:[A-Za-z0-9-]{0,61}[A-Za-z0-9])?)(?:\.[A-Za-z0-9](?:[A-Za-z0-9-]{0,61}"
                   r"[A-Za-z0-9])?)*\.?")
_IPV6 = re.compile(r"\[[0-9A-Fa-f:.]+(?:%[\w.-]+)?\]")
_EXAMPLE = "tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786"


def _inproc_running(rest: str) -> bool:
    """Whether `inproc://rest` is a listener of this process (distributed's in-process comm)."""
    inproc = sys.modules.get("distributed.comm.inproc")  # not imported: nothing listens here
    if inproc is None:
        return False
    try:
        return inproc.global_manager.get_listener_for(rest) is not None
    except (ValueError, AttributeError):
        return False


def scheduler_address(text: str) -> str:
    """`text` if it is a scheduler address these commands can connect to (see the module),
    else ValueError naming the problem and the expected form."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"the address is empty; expected {_EXAMPLE}")
    if text != text.strip() or any(c.isspace() or not c.isprintable() for c in text):
        raise ValueError(f"the address {text!r} contains spaces or control characters; expected {_EXAMPLE}")
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    scheme = scheme.lower()
    if scheme == "inproc":
        if _inproc_running(rest):
            return text
        raise ValueError(f"{text!r}: an inproc:// address names a scheduler inside one process, not "
                         f"one this command can reach; expected {_EXAMPLE}")
    if scheme == "tls":
        raise ValueError(f"{text!r}: tls:// needs TLS certificates, which this command has no options "
                         f"for; expected {_EXAMPLE}")
    if scheme != "tcp":
        raise ValueError(f"{text!r}: unsupported protocol {scheme + '://'!r}; expected {_EXAMPLE}")
    if rest.startswith("["):
        host, close, tail = rest.partition("]")
        host += close
        port_sep, port = tail[:1], tail[1:]
        good_host = bool(_IPV6.fullmatch(host))
    else:
        host, port_sep, port = rest.rpartition(":")
        if not port_sep:
            host, port = rest, ""
        good_host = bool(_HOST.fullmatch(host)) and len(host) <= 253
    if not host:
        raise ValueError(f"{text!r}: no host; expected {_EXAMPLE}")
    if not good_host:
        raise ValueError(f"{text!r}: {host!r} is not a host name or IP address; expected {_EXAMPLE}")
    if not port_sep or not port:
        raise ValueError(f"{text!r}: no port; expected {_EXAMPLE}")
    if not (port.isascii() and port.isdigit() and 1 <= int(port) <= 65535):
        raise ValueError(f"{text!r}: the port {port!r} is not a number from 1 to 65535; expected {_EXAMPLE}")
    return text


def scheduler_argument(text: str) -> str:
    """`scheduler_address` as an argparse type (`--scheduler` of mmpr-plan and mmpr-analyze):
    the address, or argparse.ArgumentTypeError saying why, checked before any scenario is read
    or any connection tried."""
    try:
        return scheduler_address(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
