"""Tidy rows and atomic table output (one row per case, stable column order)."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pandas as pd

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


def _atomic(path: Path, write) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def write_table(df: pd.DataFrame, path) -> None:
    """Parquet (or CSV by suffix), written to a temp file and renamed: never half-written."""
    path = Path(path)
    if path.suffix == ".csv":
        flat = df.drop(columns=[c for c in df.columns if df[c].map(type).eq(list).any()])
        _atomic(path, lambda tmp: flat.to_csv(tmp, index=False, float_format="%.10g"))
    else:
        _atomic(path, lambda tmp: df.to_parquet(tmp, index=False))


def write_text(text: str, path) -> None:
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
    _atomic(Path(path), write)
