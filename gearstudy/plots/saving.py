"""Writing figures: byte-reproducible, each file written atomically (a temporary file beside the
target, then ``os.replace``, through :func:`gearstudy.core.io.atomic_write`, like every output of
the package)."""

from __future__ import annotations

from functools import partial
from pathlib import Path

from matplotlib.figure import Figure

from gearstudy.core.io import atomic_write
from gearstudy.plots.style import style

_METADATA = {
    "svg": {"Date": None, "Creator": "gearstudy (matplotlib)"},
    "png": {"Software": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": "gearstudy (matplotlib)"},
}


def _freeze_layout(fig: Figure) -> None:
    """Run the constrained layout once, then fix the axes where they are.

    Constrained layout is not idempotent (each draw starts from the previous positions), so a
    figure saved twice, or as SVG then PNG, would differ by fractions of a point. Freezing after
    one layout pass makes every save of the figure identical, and a fresh figure always gets the
    same layout. Modify the figure before the first save.
    """
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    eng = fig.get_layout_engine()
    if eng is None or isinstance(eng, PlaceHolderLayoutEngine):
        return
    with style():
        fig.draw_without_rendering()
    fig.set_layout_engine("none")


def save(fig: Figure, path_without_ext, formats=("svg", "png"), dpi: int = 150) -> list[Path]:
    """Write ``fig`` to ``path_without_ext.<fmt>`` for each format; returns the paths written.

    Output is byte-reproducible for a given matplotlib version: SVG hash salt "gearstudy",
    text as paths, no date/software metadata, PNG (and raster parts) at ``dpi``. Formats:
    svg, png, pdf. Parent directories are created. Each file is written to a temporary file in
    its directory and renamed over the target (:func:`gearstudy.core.io.atomic_write`): a reader
    never sees a half-written figure, and a failed save leaves the previous file as it was. The
    first save freezes the figure's constrained layout (see :func:`_freeze_layout`), so finish
    editing the figure before it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (from a figure function of :mod:`gearstudy.plots`).
    path_without_ext : str or path
        The target without extension; ``.<fmt>`` is appended for each format.
    formats : sequence of str
        ``"svg"``, ``"png"`` and/or ``"pdf"`` (case and a leading dot ignored).
    dpi : int
        Resolution of the PNG and of raster parts (dots per inch).

    Returns
    -------
    list of pathlib.Path
        The files written, in the order of ``formats``.

    Raises
    ------
    ValueError
        A format other than svg, png, pdf (the formats before it are written).
    """
    base = Path(path_without_ext)
    base.parent.mkdir(parents=True, exist_ok=True)
    _freeze_layout(fig)
    out = []
    for fmt in formats:
        fmt = fmt.lower().lstrip(".")
        if fmt not in _METADATA:
            raise ValueError(f"save: format {fmt!r} not supported; use one of {sorted(_METADATA)}")
        path = base.with_name(base.name + "." + fmt)
        with style():
            atomic_write(path, partial(fig.savefig, format=fmt, dpi=dpi, metadata=_METADATA[fmt]))
        out.append(path)
    return out
