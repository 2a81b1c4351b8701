"""The house style of gearstudy's figures, applied by a context, never to matplotlib's global state.

:func:`style` is ``matplotlib.rc_context`` over :data:`_STYLE`: every figure function builds its
figure inside ``with style():`` (fonts, sizes and line widths are fixed on the artists as they are
created; :func:`gearstudy.plots.convergence` alone is built outside it, as it always was), and :func:`gearstudy.plots.save` draws and writes inside it again (hatch widths, path
simplification, the SVG hash salt and text-as-paths are read at draw time). On leaving the context
matplotlib's rcParams are as they were: importing or using ``gearstudy.plots`` changes nothing global.

Figures are :class:`matplotlib.figure.Figure` objects on their own Agg canvas (:func:`new_figure`),
so no pyplot backend is chosen or changed; the canvas applies the house style to a plain
``fig.savefig(...)`` too, so that is reproducible without :func:`gearstudy.plots.save` (which
adds the fixed metadata, the frozen layout and the atomic write).
"""

from __future__ import annotations

import matplotlib as mpl
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

# Settings read when a figure is written (SVG element ids from a fixed salt, text as paths so the
# SVG looks the same in a browser and in WeasyPrint whatever fonts are installed).
_SAVE_RC = {"svg.hashsalt": "gearstudy", "svg.fonttype": "path"}

_STYLE = {
    **_SAVE_RC,
    "font.family": "DejaVu Sans",  # bundled with matplotlib: same metrics everywhere
    "font.size": 8.0,
    "axes.titlesize": 8.5,
    "axes.labelsize": 8.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "legend.fontsize": 7.0,
    "legend.title_fontsize": 7.0,
    "figure.titlesize": 9.0,
    "axes.linewidth": 0.7,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "lines.linewidth": 1.0,
    "lines.markersize": 4.0,
    "axes.grid": False,
    "grid.linewidth": 0.4,
    "grid.alpha": 0.5,
    "legend.frameon": False,
    "axes.formatter.use_mathtext": False,  # mathtext tick labels cost ~2/3 of the render time
    "axes.formatter.limits": (-3, 4),
    "mathtext.default": "regular",
    "hatch.linewidth": 0.6,
    "hatch.color": "0.45",
    "path.simplify": True,
}

WIDTH_IN = 7.5  # A4 text width with ~2 cm margins

#: Fixed regime colours (Okabe-Ito palette, colour-blind safe).
REGIME_COLORS = {
    "no-contact": "#56B4E9",  # sky blue
    "no-impact": "#009E73",  # bluish green
    "single-sided": "#E69F00",  # orange
    "double-sided": "#D55E00",  # vermillion
}
#: Colour (with hatching) of cases whose status is not "ok".
NOT_OK_COLOR = "#DDDDDD"
NOT_OK_LABEL = "not converged / failed"
NOT_OK_HATCH = "////"

UP_COLOR, DOWN_COLOR = "#0072B2", "#D55E00"

# period-k colours: fixed per k, blues -> greens -> yellows (k = 1 … 16)
PERIOD_COLORS = [
    "#08519C", "#4292C6", "#009E73", "#74C476", "#B8DE6F", "#F0E442", "#FEC44F", "#FE9929",
    "#EC7014", "#CC4C02", "#993404", "#8C6D31", "#BD9E39", "#E7BA52", "#E7CB94", "#C7C7C7",
]
QUASI_COLOR = "#CC79A7"  # reddish purple
CHAOS_COLOR = "#222222"  # near black


def style():
    """The house style as a matplotlib rc context.

    The house style as a context: ``with style(): ...`` (``matplotlib.rc_context``; the
    previous rcParams come back on exit, also after an exception).

    Returns
    -------
    contextlib.AbstractContextManager
        ``matplotlib.rc_context(_STYLE)``.
    """
    return mpl.rc_context(_STYLE)


class _Canvas(FigureCanvasAgg):
    """Agg canvas chosen per figure (pyplot's backend is neither set nor needed) that writes in the
    house style, so a plain ``fig.savefig(...)`` gets the fixed SVG salt and text as paths too."""

    def print_figure(self, *args, **kwargs):
        with style():
            return super().print_figure(*args, **kwargs)


def new_figure(**kwargs) -> Figure:
    """A :class:`~matplotlib.figure.Figure` (same arguments) on its own house-style Agg canvas.

    Parameters
    ----------
    **kwargs
        Arguments of :class:`matplotlib.figure.Figure` (``figsize`` in inches, ``layout``, ...).

    Returns
    -------
    matplotlib.figure.Figure
        With a canvas that writes in the house style (a plain ``fig.savefig`` too); no pyplot
        state.
    """
    fig = Figure(**kwargs)
    _Canvas(fig)
    return fig
