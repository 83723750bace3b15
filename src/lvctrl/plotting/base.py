"""What every figure shares: matplotlib imported lazily, and a figure written whole or not at all.

>>> {k: str(p) for k, p in figure_paths("out", "pid_32hz", ["psd", "srs"]).items()}
{'psd': 'out/pid_32hz_psd.png', 'srs': 'out/pid_32hz_srs.png'}
"""

from __future__ import annotations

from pathlib import Path

from ..outputs import atomic_open

__all__ = ["pyplot", "finish", "figure_paths"]


def pyplot():
    import matplotlib.pyplot as plt  # falls back to Agg where there is no display

    return plt


def finish(fig, path: str | Path | None):
    """Write ``fig`` to ``path`` (its format by the suffix, PNG without one), whole or not at
    all, and close it; None: return it open (a notebook shows it)."""
    if path is not None:
        import io

        try:
            fmt = Path(path).suffix.lstrip(".").lower() or "png"
            buf = io.BytesIO()  # drawn in memory, then written through one checked file write
            fig.savefig(buf, format=fmt, dpi=120, bbox_inches="tight")
            with atomic_open(path, "wb") as fh:  # a full disk or device raises here, named
                fh.write(buf.getvalue())
        finally:
            pyplot().close(fig)
    return fig


def figure_paths(directory: str | Path, stem: str, names) -> dict:
    """``{name: directory/<stem>_<name>.png}`` for a set of figures, the folder made."""
    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    return {name: folder / f"{stem}_{name}.png" for name in names}
