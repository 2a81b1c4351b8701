"""The report's sanity panel: what a reader should know about the gear pair before trusting a result.

The numbers come from :func:`gearstudy.analysis.sanity.sanity_panel` (the same panel as the CLI's JSON),
computed by the pipeline's `sanity` stage (``results/sanity.json``, :func:`gearstudy.stages.pair.stage_sanity`);
this module only formats them: the report solves no eigenproblem while rendering.
"""
from __future__ import annotations

from gearstudy.report.format import DASH, fmt_num, fmt_pct


def _freqs(values) -> str:
    vals = [fmt_num(v, 4) for v in values]
    return ", ".join(vals) + " Hz" if vals else DASH


def _ratios(values) -> str:
    return ", ".join(fmt_num(v, 3) for v in values) if values else DASH


def sanity_context(sanity: dict | None) -> dict:
    """The report's sanity panel of the study's pair.

    Rows (label, value) of the panel, its warnings and notes, for the study's base pair
    (``sanity``: the content of results/sanity.json).

    Parameters
    ----------
    sanity : dict or None
        The content of results/sanity.json (:func:`gearstudy.stages.pair.sanity_document`).

    Returns
    -------
    dict
        ``rows`` ((label, text) pairs), ``warnings``, ``notes``, ``geometry_ok``,
        ``mesh_damping_always``, ``source``.

    Raises
    ------
    FileNotFoundError
        ``sanity`` is missing (stage `sanity` did not run).
    """
    if not sanity:
        raise FileNotFoundError("report input 'sanity' (results/sanity.json, stage `sanity`) is missing")
    panel = sanity["panel"]
    nf, dr, load, geo = (panel["natural_frequencies_hz"], panel["damping_ratios"], panel["static_load"],
                         panel["geometry"])
    rows = [
        ("natural frequencies, teeth in contact", _freqs(nf["contact"])),
        ("natural frequencies, no contact (|δ| ≤ b)", _freqs(nf["no_contact"])),
        ("modal damping ratios, in contact", _ratios(dr["contact"])),
        ("modal damping ratios, no contact", _ratios(dr["no_contact"])),
        (f"static load path ({load['state']})",
         f"{fmt_pct(load['T1_to_ground_share'])} of T1 to ground through kt1, "
         f"{fmt_pct(load['T1_through_mesh_share'])} through the mesh (static mesh force "
         f"{fmt_num(load['mesh_force_N'], 4, 'N')})"),
        ("incremental load path (a change of T1)",
         f"{fmt_pct(load['T1_increment_to_ground_share'])} to ground through kt1 (stiffnesses only)"),
        (f"geometry: base radii vs z·m/2·cos {fmt_num(geo['pressure_angle_deg'], 3, exact=True)}°",
         f"rb1 = {fmt_num(geo['rb1_m'], 4, 'm')} vs {fmt_num(geo['rb1_standard_m'], 4, 'm')} "
         f"({fmt_num(100 * geo['rb1_rel_diff'], 2, '%', sign=True)}); rb2 = {fmt_num(geo['rb2_m'], 4, 'm')} vs "
         f"{fmt_num(geo['rb2_standard_m'], 4, 'm')} ({fmt_num(100 * geo['rb2_rel_diff'], 2, '%', sign=True)})"),
    ]
    return {"rows": rows, "warnings": list(panel["warnings"]), "notes": list(panel["notes"]),
            "geometry_ok": bool(geo["ok"]), "mesh_damping_always": sanity["mesh_damping"] == "always",
            "source": "gearstudy.analysis.sanity.sanity_panel"}
