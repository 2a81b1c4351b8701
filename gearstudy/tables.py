"""Tidy rows and atomic file output (one row per case, stable column order)."""
from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

if TYPE_CHECKING:  # the report and the figures write files too; they need not import the solver
    from .params import GearPair
    from .solver import CaseResult

CASE_COLUMNS = [
    "case_id", "backlash_m", "cm", "damping_scale", "speed_rpm", "mesh_hz", "status", "regime",
    "motion", "period", "impacts_drive", "impacts_back", "dte_min_m", "dte_max_m", "dte_rms_m",
    "dte_amp_m", "force_rms_N", "force_max_N", "lle_per_s", "lle_error_per_s", "transient_s",
]


def case_row(pair: GearPair, res: CaseResult, **labels) -> dict:
    row = {
        "backlash_m": pair.backlash_m, "cm": pair.cm, "damping_scale": 1.0,
        "speed_rpm": pair.speed_rpm, "mesh_hz": pair.mesh_hz, "status": res.status,
        "regime": res.regime, "motion": res.motion, "period": res.period or 0,
        "impacts_drive": res.impacts_per_period["drive"], "impacts_back": res.impacts_per_period["back"],
        "dte_min_m": res.dte_min_m, "dte_max_m": res.dte_max_m, "dte_rms_m": res.dte_rms_m,
        "dte_amp_m": res.dte_amp_m, "force_rms_N": res.force_rms_N, "force_max_N": res.force_max_N,
        "lle_per_s": res.lle_per_s, "lle_error_per_s": res.lle_error_per_s,
        "transient_s": res.transient_s,
    }
    row.update(labels)
    return row


def atomic_write(path, data) -> Path:
    """Write ``path`` all at once: to a temporary file beside it, then rename (never half-written).

    ``data`` is ``bytes``, ``str`` (UTF-8) or a function ``write(tmp_path)`` that writes the file
    (``df.to_parquet``, ``fig.savefig``…). The temporary file is created with mode 0o666 minus the
    umask (0644 under umask 022), so results stay readable by group and others, as any file
    ``open()`` creates; ``tempfile.mkstemp`` would leave 0600. The package's only atomic writer.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    while True:
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            break
        except FileExistsError:
            continue
    try:
        if callable(data):
            data(tmp)
        else:
            tmp.write_bytes(data.encode("utf-8") if isinstance(data, str) else bytes(data))
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def write_table(df: pd.DataFrame, path) -> None:
    """Parquet (or CSV by suffix), written to a temp file and renamed: never half-written."""
    path = Path(path)
    if path.suffix == ".csv":
        flat = df.drop(columns=[c for c in df.columns if df[c].map(type).eq(list).any()])
        atomic_write(path, lambda tmp: flat.to_csv(tmp, index=False, float_format="%.10g"))
    else:
        atomic_write(path, lambda tmp: df.to_parquet(tmp, index=False))


def write_text(text: str, path) -> None:
    atomic_write(path, text)
