"""Rendering: one Jinja2 template and one stylesheet give a self-contained HTML file and an A4 PDF.

The template and stylesheet ship with the package (``gearstudy/report/templates/``), so the report
builds from a non-editable install too; the workflow passes the files its `report` rule declares
(``--template``, ``--style``). The HTML embeds the figures as ``data:`` URIs and the stylesheet
inline; the PDF goes through WeasyPrint (``@media print``: A4, page numbers, table of contents via
``target-counter``). Both files are written atomically and are a pure function of the inputs (no
build timestamp; the run date shown is the one in provenance.json).
"""
from __future__ import annotations

import logging
from pathlib import Path

import jinja2
import yaml
from markupsafe import Markup

from gearstudy.config.study import is_train
from gearstudy.core.io import atomic_write
from gearstudy.report.context import build_context
from gearstudy.report.format import fmt_num
from gearstudy.report.load import ReportInputs, load_results

TEMPLATES = Path(__file__).resolve().parent / "templates"
TEMPLATE = TEMPLATES / "template.html.j2"
TRAIN_TEMPLATE = TEMPLATES / "train.html.j2"  # a gear-train study (config key ``train``)
STYLESHEET = TEMPLATES / "style.css"


def _environment(template_dir: Path) -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(template_dir)),
        autoescape=True,  # config titles, claims etc. are data: always escaped
        undefined=jinja2.StrictUndefined,
        trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
    )
    env.filters["num"] = fmt_num
    return env


def render_html(context: dict, template=None, style=None, for_print: bool = False) -> str:
    """The report's HTML from its context.

    The report HTML from ``context`` (:func:`build_context`); ``template`` and ``style`` are
    file paths, by default the package's own. ``for_print``: the HTML the PDF is made from (the
    figures' PNG files instead of their SVG: WeasyPrint draws a dense SVG path by path).

    Parameters
    ----------
    context : dict
        Every string the template shows (:func:`build_context`, or
        :func:`gearstudy.report.train.build_train_context` with the train template).
    template : path, optional
        Jinja2 template (default TEMPLATE); its directory is the loader's (includes).
    style : path, optional
        Stylesheet inlined into the HTML (default STYLESHEET).
    for_print : bool
        The HTML the PDF is made from.

    Returns
    -------
    str
        The HTML, self-contained (figures as ``data:`` URIs, the stylesheet inline).
    """
    template = Path(template) if template else TEMPLATE
    css = Path(style or STYLESHEET).read_text(encoding="utf-8")
    env = _environment(template.parent)
    return env.get_template(template.name).render(**context, stylesheet=Markup(css), for_print=for_print)


def _data_only_fetcher():
    """A WeasyPrint URL fetcher that serves data: URIs only (the report must be self-contained)."""
    try:  # WeasyPrint >= 66
        from weasyprint.urls import URLFetcher

        return URLFetcher(allowed_protocols={"data"})
    except ImportError:  # older WeasyPrint: a plain function
        from weasyprint import default_url_fetcher

        def fetch(url, *args, **kwargs):
            if not url.startswith("data:"):
                raise ValueError(f"report is self-contained; refusing to fetch {url}")
            return default_url_fetcher(url, *args, **kwargs)

        return fetch


def render_pdf(html: str) -> bytes:
    """The PDF of the report HTML (WeasyPrint, print media).

    Only ``data:`` URIs are fetched (the report is self-contained).

    Parameters
    ----------
    html : str
        The report HTML (:func:`render_html` with ``for_print=True``).

    Returns
    -------
    bytes
        The PDF (A4, page numbers, table of contents).
    """
    import weasyprint

    log = logging.getLogger("weasyprint")
    level = log.level
    log.setLevel(logging.ERROR)  # screen-only CSS (overflow-x, …) would otherwise warn
    try:
        return weasyprint.HTML(string=html, url_fetcher=_data_only_fetcher(), base_url=".").write_pdf()
    finally:
        log.setLevel(level)


def build_report(inputs, out_html, out_pdf=None, *, template=None, style=None) -> tuple[Path, Path | None]:
    """Render the report to a self-contained HTML file and an A4 PDF.

    Render the report of ``inputs`` (:class:`~gearstudy.report.load.ReportInputs` or a results
    directory) to ``out_html`` (self-contained HTML) and ``out_pdf`` (A4 PDF; skipped if None).
    Returns the two paths. The PDF is rendered before either file is replaced, so a failure
    leaves the old files.

    A gear-train study (config key ``train``) gets the train context and template
    (:mod:`gearstudy.report.train`); both files are written atomically.

    Parameters
    ----------
    inputs : ReportInputs or path
        The files the report reads (:class:`~gearstudy.report.load.ReportInputs`), or a results
        directory of the pipeline's layout (:meth:`ReportInputs.from_results_dir`).
    out_html : path
        The self-contained HTML file.
    out_pdf : path, optional
        The A4 PDF; None: no PDF.
    template : path, optional
        Jinja2 template (default TEMPLATE, or TRAIN_TEMPLATE for a train study).
    style : path, optional
        Stylesheet (default STYLESHEET).

    Returns
    -------
    tuple of pathlib.Path
        (html, pdf); pdf None when ``out_pdf`` is None.

    Raises
    ------
    FileNotFoundError
        A required input (figure cases, provenance, config; a pair study also sanity.json) is
        missing.
    ValueError
        A table without the columns the report reads, or malformed claims.
    """
    if not isinstance(inputs, ReportInputs):
        inputs = ReportInputs.from_results_dir(inputs)
    inputs.check()
    config = yaml.safe_load(Path(inputs.config).read_text(encoding="utf-8")) or {}
    if is_train(config):
        from gearstudy.report.train import build_train_context, load_train_results

        context, template = build_train_context(load_train_results(inputs, config)), template or TRAIN_TEMPLATE
    else:
        context = build_context(load_results(inputs))
    html = render_html(context, template, style)
    pdf = render_pdf(render_html(context, template, style, for_print=True)) if out_pdf is not None else None
    out_html = atomic_write(out_html, html)
    if out_pdf is not None:
        out_pdf = atomic_write(out_pdf, pdf)
    return out_html, out_pdf
