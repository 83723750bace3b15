"""The ``lvctrl`` console script and ``python -m lvctrl``: a Ctrl-C answered from the first
instant of the command's start-up.

The console script imports this module, and only it, before anything else of the command; it
imports nothing but ``os``, ``signal`` and ``sys``.  :func:`run` first replaces
Python's own SIGINT handler, whose ``KeyboardInterrupt`` during the command's imports (about
50-100 ms of them: argparse, the commands' table) would end the process with a traceback, by
one that ends it with one line and status 130 (nothing is written before the command runs,
so nothing is cut short); then :func:`lvctrl._cli.run` installs the command's own.  A SIGINT
ignored by whoever started the process (a background job) stays ignored.

>>> import lvctrl.__main__ as entry
>>> entry.STARTING_LINE
b'lvctrl: interrupted\\n'
"""

import os
import signal
import sys

__all__ = ["run", "STARTING_LINE"]

#: what a Ctrl-C during the start-up writes on stderr (status 130)
STARTING_LINE = b"lvctrl: interrupted\n"


def _during_start(signum, frame):
    """A Ctrl-C while the command's modules load: one line, status 130, at once."""
    try:
        os.write(2, STARTING_LINE)
    except OSError:  # stderr closed (``2>&-``): the status says it
        pass
    os._exit(130)


def run() -> int:
    """Run the ``lvctrl`` command (:func:`lvctrl._cli.run`), Ctrl-C handled while it loads."""
    mine = signal.getsignal(signal.SIGINT) is signal.default_int_handler
    if mine:
        signal.signal(signal.SIGINT, _during_start)
    from ._cli import run as command

    try:
        if mine:  # the command installs its own (it leaves a handler not Python's alone)
            signal.signal(signal.SIGINT, signal.default_int_handler)
        return command()
    except KeyboardInterrupt:  # in the instant before the command's handler is in place
        _during_start(signal.SIGINT, None)


if __name__ == "__main__":  # pragma: no cover - python -m lvctrl
    sys.exit(run())
