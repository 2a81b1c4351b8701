"""The gearstudy report: pipeline results -> one self-contained HTML file and an A4 PDF.

One concern per module: :mod:`.format` (numbers and labels), :mod:`.load` (reading the declared
input files), :mod:`.context` (every number and sentence shown), :mod:`.render` (template, HTML,
PDF). It never runs the solver; every number shown is computed from the tables. In the pipeline
``gearstudy stage report`` calls :func:`build_report`; by hand: ``python -m gearstudy.report
RESULTS_DIR OUT_HTML OUT_PDF``.
"""
from __future__ import annotations

import argparse
import sys

from gearstudy.report import render
from gearstudy.report.context import build_context
from gearstudy.report.format import fmt_duration, fmt_num, fmt_pm
from gearstudy.report.load import ReportInputs, load_results
from gearstudy.report.render import STYLESHEET, TEMPLATE, render_html, render_pdf

__all__ = ["ReportInputs", "build_report", "build_context", "render_html", "render_pdf", "load_results",
           "fmt_num", "fmt_pm", "fmt_duration", "main", "TEMPLATE", "STYLESHEET"]


def build_report(inputs, out_html, out_pdf=None, *, template=None, style=None):
    """Render the report to a self-contained HTML file and an A4 PDF.

    :func:`gearstudy.report.render.build_report`; on import this docstring is replaced by that one.

    Parameters
    ----------
    inputs : ReportInputs or path
        The files the report reads, or a results directory of the pipeline's layout.
    out_html : path
        The HTML file written.
    out_pdf : path, optional
        The PDF file written; None: no PDF.
    template : path, optional
        Jinja2 template (default the package's).
    style : path, optional
        Stylesheet (default the package's).

    Returns
    -------
    tuple of pathlib.Path
        (html, pdf); pdf None when not asked for.
    """
    return render.build_report(inputs, out_html, out_pdf, template=template, style=style)


build_report.__doc__ = render.build_report.__doc__


def main(argv=None) -> int:
    """``python -m gearstudy.report RESULTS_DIR OUT_HTML OUT_PDF [--template T] [--style S]``.

    Builds the report of a results directory (:func:`build_report`) and prints the two paths.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0 (exit status).
    """
    ap = argparse.ArgumentParser(prog="python -m gearstudy.report",
                                 description="Build the gearstudy report (HTML + PDF) from a results directory.")
    ap.add_argument("results_dir", help="results directory written by the pipeline")
    ap.add_argument("out_html", help="output HTML file (self-contained)")
    ap.add_argument("out_pdf", help="output PDF file (A4)")
    ap.add_argument("--template", default=None, help=f"Jinja2 template (default {TEMPLATE})")
    ap.add_argument("--style", default=None, help=f"stylesheet (default {STYLESHEET})")
    args = ap.parse_args(argv)
    html, pdf = build_report(args.results_dir, args.out_html, args.out_pdf, template=args.template,
                             style=args.style)
    print(html)
    print(pdf)
    return 0
