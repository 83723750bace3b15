"""Nothing lost: every file lvctrl writes is written whole or not at all.

A writer opens a temporary file in the target's own directory (so the final rename
stays on one file system), writes it, flushes it to disk and renames it over the
target (``os.replace``, atomic on POSIX and Windows).  If anything goes wrong
on the way (a full disk, Ctrl-C, a crash in the computation that feeds it) the
temporary file is removed and the previous file, if any, is left as it was.  Two
processes writing the same target each rename a complete file of their own; the
last one wins, and the file is never a mix.

:func:`check_output_file` and :func:`check_output_dir` check a location before a
computation starts (``lvctrl`` calls them on every output option first), with a
message that names the option, the path and what is wrong.

>>> import tempfile, pathlib
>>> target = pathlib.Path(tempfile.mkdtemp()) / "table.csv"
>>> with atomic_open(target, "w") as fh:
...     _ = fh.write("a,b\\n1,2\\n")
>>> target.read_text()
'a,b\\n1,2\\n'
"""

from __future__ import annotations

import contextlib
import csv
import os
import tempfile
import time
from pathlib import Path

from .errors import InputError, OutputError, WriteError

__all__ = ["csv_rows", "atomic_open", "atomic_path", "check_output_file", "check_output_dir",
           "number", "finite_or_none", "Progress"]


def number(value, fmt: str = "g", missing: str = "n/a") -> str:
    """``value`` formatted with ``fmt``, or ``missing`` for a value that is not a finite number
    (None, NaN, an infinity): no ``nan`` or ``inf`` in a table or report lvctrl prints.

    >>> number(0.5, ".2f"), number(float("nan")), number(float("inf"), ".1f", "none")
    ('0.50', 'n/a', 'none')
    """
    import math

    try:
        v = float(value)
    except (TypeError, ValueError):
        return missing
    return f"{v:{fmt}}" if math.isfinite(v) else missing


def finite_or_none(value):
    """``value`` with every float that is not finite (in dicts, lists and tuples) as None: what
    JSON (which has no NaN) writes as null."""
    import math

    if isinstance(value, dict):
        return {k: finite_or_none(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_none(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _file_mode(target: Path) -> int:
    """The mode a new output gets: the existing file's, else ``0o666`` less the umask (what
    ``open`` would give; ``mkstemp``'s own 0o600 is not kept)."""
    try:
        return target.stat().st_mode & 0o7777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


@contextlib.contextmanager
def atomic_path(path: str | Path, suffix: str | None = None):
    """Yield a temporary path beside ``path``; on success rename it onto ``path``.

    For writers that take a file name (``savefig``, ``np.savez``).  ``suffix`` is the
    temporary file's extension (default: the target's), which some writers use to
    choose the format.
    """
    target = Path(path)
    if target.is_symlink():  # a link is kept: the file it points to is what is written
        target = Path(os.path.realpath(target))
    if target.exists() and not target.is_file():
        # a device, a FIFO or a terminal (/dev/stdout, a named pipe): written in place,
        # never renamed over
        yield target
        return
    directory = target.parent  # "." for a bare file name
    directory.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix if suffix is None
                               else suffix, dir=directory)
    os.close(fd)
    try:
        yield Path(tmp)
        _fsync(tmp)
        os.chmod(tmp, _file_mode(target))
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "w", **kwargs):
    """``open(path, mode)`` that writes to a temporary file and renames it into place."""
    if not any(c in mode for c in "wx"):
        raise InputError(f"mode: got {mode!r}; allowed: a write mode ('w', 'wb')")
    try:
        with atomic_path(path) as tmp:
            with open(tmp, mode, **kwargs) as fh:
                yield fh
                fh.flush()
    except WriteError:
        raise
    except OSError as err:  # name the file asked for (not its temporary twin), and say it was being written
        raise WriteError(err.errno, err.strerror, str(path)) from None


@contextlib.contextmanager
def csv_rows(path: str | Path, provenance=None, suffix: str = ""):
    """A ``csv.writer`` on ``path`` (:func:`atomic_open`: a temporary file renamed into place),
    its first line the ``#`` line naming what made the rows (``provenance.line()`` and ``suffix``;
    none when ``provenance`` is None)."""
    with atomic_open(path, "w", newline="") as fh:
        if provenance is not None:
            fh.write(provenance.line() + suffix + "\n")
        yield csv.writer(fh)


def _fsync(path: str | Path) -> None:
    with open(path, "rb") as fh:
        os.fsync(fh.fileno())


def _writable_dir(directory: Path, option: str, given: Path) -> None:
    """Raise :class:`OutputError` unless ``directory`` takes a new file (tried, not assumed:
    ``os.access`` says yes to root on a read-only file system)."""
    where = "" if directory == given else f": its folder {str(directory)!r}"
    try:
        fd, probe = tempfile.mkstemp(prefix=".lvctrl-probe-", dir=directory)
    except OSError as err:
        raise OutputError(f"{option}: got {str(given)!r}{where} is not writable ({err.strerror}); "
                          "allowed: a location lvctrl can write") from None
    os.close(fd)
    os.unlink(probe)


def check_output_file(path: str | Path | None, option: str) -> None:
    """Check that ``path`` (given as ``option``) can be written: it is not a directory and
    its folder exists and is writable, or can be created.  None passes (no output asked for)."""
    if path is None:
        return
    target = Path(path)
    if target.is_symlink():  # written through the link: its destination is what must be writable
        target = Path(os.path.realpath(target))
    if target.is_dir():
        raise OutputError(f"{option}: got {str(path)!r}, which is a directory; allowed: a file name")
    if target.exists() and not target.is_file():
        return  # a device or a pipe: written in place
    _check_dir(target.parent, option, target)
    if target.exists() and not os.access(target, os.W_OK):
        raise OutputError(f"{option}: got {str(target)!r}, which is not writable; allowed: a "
                          "writable file")


def check_output_dir(path: str | Path | None, option: str) -> None:
    """Check that the directory ``path`` (given as ``option``) can be written to, or, if it
    does not exist yet, created (its nearest existing ancestor is a writable directory).
    Nothing is created here: a command that then fails on its input leaves no folder.
    None passes."""
    if path is None:
        return
    link = Path(path)
    if link.is_symlink() and not link.exists():
        raise OutputError(f"{option}: got {str(path)!r}, a link to {os.readlink(link)!r}, which does not exist; "
                          "allowed: a directory, or a link to one")
    _check_dir(Path(os.path.realpath(link)) if link.is_symlink() else link, option, link)


def _check_dir(target: Path, option: str, given: Path) -> None:
    if target.exists() and not target.is_dir():
        raise OutputError(f"{option}: got {str(given)!r}, where {str(target)!r} is a file; allowed: "
                          "a directory")
    ancestor = target
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputError(f"{option}: got {str(given)!r}, under {str(ancestor)!r}, which is a "
                          "file; allowed: a directory that exists or can be created")
    _writable_dir(ancestor, option, given)


class Progress:
    """A progress line on stderr for a job of ``total`` steps, ``label: i/total what, t s``:
    rewritten in place on a terminal, else (a log) a line at every tenth of the job and at its
    end; nothing when not ``on``.

    >>> p = Progress("schedule", 3, "instants", on=False)
    >>> p.step(), p.done
    (1, 1)
    """

    def __init__(self, label: str, total: int, what: str = "", *, on: bool = True):
        self.label, self.total, self.what, self.on = label, int(total), what, bool(on)
        self.done, self._t0, self._open = 0, time.perf_counter(), False

    def step(self, note: str = "") -> int:
        """One more step done (``note`` said after it); the steps done."""
        return self.update(self.done + 1, note)

    def update(self, done: int, note: str = "") -> int:
        """``done`` steps done (``note`` said after them); the steps done."""
        import sys

        before, self.done = self.done, int(done)
        tty = sys.stderr.isatty()
        tenth = max(1, -(-self.total // 10))
        if self.on and (tty or self.done >= self.total or self.done // tenth > before // tenth):
            end = "\r" if tty and self.done < self.total else "\n"
            self._open = end == "\r"
            extra = f", {note}" if note else ""
            print(f"{self.label}: {self.done}/{self.total} {self.what}{extra}, {time.perf_counter() - self._t0:.1f} s",
                  file=sys.stderr, end=end, flush=True)
        return self.done

    def close(self) -> None:
        """End a line left open on a terminal (a job stopped short of its total)."""
        import sys

        if self._open:
            print(file=sys.stderr, flush=True)
            self._open = False
