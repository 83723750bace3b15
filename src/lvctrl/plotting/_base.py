"""What every figure shares: matplotlib imported lazily, and a figure written whole or not at all.

>>> {k: str(p) for k, p in figure_paths("out", "pid_32hz", ["psd", "srs"]).items()}
{'psd': 'out/pid_32hz_psd.png', 'srs': 'out/pid_32hz_srs.png'}
"""

from __future__ import annotations

from pathlib import Path

from .._outputs import atomic_open

__all__ = ["pyplot", "finish", "figure_paths", "provenance_of"]


def pyplot():
    import matplotlib.pyplot as plt  # falls back to Agg where there is no display

    return plt


def provenance_of(obj):
    """The :class:`lvctrl._provenance.Provenance` of what a figure draws (an object's
    ``provenance``, or the first of a list's), or None."""
    if obj is None:
        return None
    if hasattr(obj, "line") and hasattr(obj, "lvctrl_version"):
        return obj
    p = getattr(obj, "provenance", None)
    if p is not None:
        return p
    if isinstance(obj, (list, tuple)) and obj:
        return provenance_of(obj[0])
    return None


#: the metadata key each format keeps a figure's provenance under
_METADATA_KEY = {"png": "Description", "svg": "Description", "pdf": "Subject"}


def finish(fig, path: str | Path | None, of=None):
    """Write ``fig`` to ``path`` (its format by the suffix, PNG without one), whole or not at
    all, and close it; None: return it open (a notebook shows it).  ``of``: what it draws,
    whose provenance (:func:`provenance_of`) goes in a footer and the file's metadata."""
    prov = provenance_of(of)
    if prov is not None:
        fig.text(0.005, 0.002, prov.line().removeprefix("# "), fontsize=5, color="0.45", ha="left", va="bottom")
    if path is not None:
        import io

        try:
            fmt = Path(path).suffix.lstrip(".").lower() or "png"
            buf = io.BytesIO()  # drawn in memory, then written through one checked file write
            meta = {_METADATA_KEY[fmt]: prov.line()} if prov is not None and fmt in _METADATA_KEY else None
            fig.savefig(buf, format=fmt, dpi=120, bbox_inches="tight", metadata=meta)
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
