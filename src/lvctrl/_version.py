"""The installed distribution's version, looked up on first use (``lvctrl.__version__``).

``importlib.metadata`` takes about 25 ms to import: ``import lvctrl`` and the ``lvctrl``
command's start-up do without it, and a command reads it only where it writes it (``--version``,
a file's provenance).

>>> from lvctrl._version import VERSION
>>> VERSION == __import__("lvctrl").__version__
True
"""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _dist_version

__all__ = ["VERSION"]

try:  # one version string: the one pyproject.toml gives the installed distribution
    VERSION = _dist_version("lvctrl")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    VERSION = "0+unknown"
