"""Matplotlib figures for gearstudy: one function per figure type, each returning a Figure.

Every function reads tidy tables (pandas DataFrames with the column names of
``gearstudy.analysis.rows.CASE_COLUMNS`` and the sweep/figure-case tables) and never runs the solver. Figures are built with
:class:`matplotlib.figure.Figure` directly on an Agg canvas of their own (no pyplot state, nothing to close).

The house style is applied by a context (``with style():``, :func:`gearstudy.plots.style.style`, a
``matplotlib.rc_context``) around each figure's creation and each save: importing or using this package changes
neither matplotlib's global rcParams nor its backend.

Save with :func:`save` to get byte-reproducible files, each written atomically: fixed SVG hash salt, text as paths
(``svg.fonttype = "path"``, so the SVG looks the same in a browser and in WeasyPrint whatever
fonts are installed), no dates or software versions in the metadata, PNG at 150 dpi.

Units on the axes: δ and b in µm, δ' in m/s, time in ms, frequency in Hz, λ in 1/s.

Modules, one per family of figures (everything public is re-exported here, so ``plots.regime_map`` etc.):

- :mod:`.style`: the house style (``style()`` context, canvas, fixed colours and width);
- :mod:`.case`: the three-panel case figure of Figs. 2-4 (:func:`figure_case`);
- :mod:`.maps`: maps over backlash × damping (:func:`regime_map`, :func:`motion_map`, :func:`lle_map`);
- :mod:`.sweeps`: :func:`speed_regimes`, :func:`bifurcation`, :func:`amplitude_vs_backlash`,
  :func:`convergence`, :func:`km_var_cases`;
- :mod:`.orbits`: continued periodic orbits, :func:`frequency_response`, :func:`regime_atlas`
  (the table :func:`gearstudy.analysis.claims.three_states` it draws is re-exported);
- :mod:`.literature`: :func:`literature_omega`, :func:`literature_portrait`, :func:`literature_km_var`,
  :func:`literature_continuation`, :func:`literature_basins`;
- :mod:`.train`: the figures of a gear-train study, one row or panel per mesh (:func:`train_case`, …);
- :mod:`.saving`: :func:`save`; :mod:`.helpers`: shared private helpers.

The submodules ``style`` and ``saving`` are not named after the functions re-exported here, so that
``gearstudy.plots.save`` is the function and ``gearstudy.plots.style`` the module.
"""

from __future__ import annotations

from gearstudy.core.vocabulary import REGIME_LABELS, REGIMES
from gearstudy.plots.case import figure_case
from gearstudy.plots.helpers import as_list  # noqa: F401  (read back by tests/test_tables.py)
from gearstudy.plots.literature import (
    literature_basins,
    literature_continuation,
    literature_km_var,
    literature_omega,
    literature_portrait,
)
from gearstudy.plots.maps import lle_map, motion_map, regime_map
from gearstudy.plots.orbits import BIFURCATION_MARKERS, frequency_response, regime_atlas, three_states
from gearstudy.plots.saving import save
from gearstudy.plots.style import NOT_OK_COLOR, NOT_OK_LABEL, REGIME_COLORS, new_figure
from gearstudy.plots.sweeps import amplitude_vs_backlash, bifurcation, convergence, km_var_cases, speed_regimes
from gearstudy.plots.train import (
    train_atlas,
    train_bifurcation,
    train_case,
    train_frequency_response,
    train_regime_maps,
    train_speed_regimes,
)

__all__ = [
    "REGIMES",
    "REGIME_LABELS",
    "REGIME_COLORS",
    "NOT_OK_COLOR",
    "NOT_OK_LABEL",
    "BIFURCATION_MARKERS",
    "new_figure",
    "figure_case",
    "train_case",
    "train_regime_maps",
    "train_speed_regimes",
    "train_bifurcation",
    "train_frequency_response",
    "train_atlas",
    "regime_map",
    "lle_map",
    "motion_map",
    "speed_regimes",
    "bifurcation",
    "amplitude_vs_backlash",
    "convergence",
    "km_var_cases",
    "literature_omega",
    "literature_portrait",
    "literature_km_var",
    "frequency_response",
    "three_states",
    "regime_atlas",
    "literature_continuation",
    "literature_basins",
    "save",
]
