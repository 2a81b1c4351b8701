"""Files written all at once: every output of gearstudy goes through :func:`atomic_write`.

Tables as parquet or CSV (list columns as JSON arrays), text, and anything a function writes to a
path (figures); a file is either the whole new content or absent, never half-written.
"""
from __future__ import annotations

import json
import math
import os
import secrets
from pathlib import Path

import numpy as np
import pandas as pd


def atomic_write(path, data) -> Path:
    """Write ``path`` all at once: to a temporary file beside it, then rename (never half-written).

    The temporary file is created with mode 0o666 minus the umask (0644 under umask 022), so results
    stay readable by group and others, as any file ``open()`` creates; ``tempfile.mkstemp`` would leave
    0600. The package's only atomic writer. The parent directory is created if missing; on any error
    (also ``KeyboardInterrupt``) the temporary file is removed and ``path`` is left as it was.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    data : bytes, str or callable
        ``bytes``, ``str`` (written as UTF-8) or a function ``write(tmp_path)`` that writes the file
        (``df.to_parquet``, ``fig.savefig``…).

    Returns
    -------
    pathlib.Path
        ``path``.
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
    """Parquet (or CSV by suffix), written to a temp file and renamed: never half-written.

    Parameters
    ----------
    df : pandas.DataFrame
        The table; written without its index.
    path : str or os.PathLike
        A ``.csv`` suffix writes CSV (floats to 10 significant digits, list columns as JSON arrays,
        :func:`csv_ready`); any other suffix writes parquet.
    """
    path = Path(path)
    if path.suffix == ".csv":
        atomic_write(path, lambda tmp: csv_ready(df).to_csv(tmp, index=False, float_format="%.10g"))
    else:
        atomic_write(path, lambda tmp: df.to_parquet(tmp, index=False))


def csv_ready(df: pd.DataFrame) -> pd.DataFrame:
    """List (and array) columns as JSON arrays (``plots.bifurcation`` and ``json.loads`` read them back).

    Parameters
    ----------
    df : pandas.DataFrame
        A table whose cells may hold lists, tuples or numpy arrays.

    Returns
    -------
    pandas.DataFrame
        A copy with every such column as JSON text (:func:`json_list`); ``df`` is not changed.
    """
    flat = df.copy()
    for column in df.columns:
        kinds = df[column].map(type)
        if (kinds.eq(list) | kinds.eq(tuple) | kinds.map(lambda t: issubclass(t, np.ndarray))).any():
            flat[column] = df[column].map(json_list)
    return flat


def json_list(value) -> str:
    """One list cell as a JSON array: numbers with NaN and inf as ``null``, strings kept as strings.

    Parameters
    ----------
    value : sequence, numpy.ndarray or None
        The cell. ``None`` or a non-finite float (a missing list) gives ``"[]"``; a list holding a
        string (the train's sanity warnings) is written as a list of strings.

    Returns
    -------
    str
    """
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "[]"
    if any(isinstance(v, str) for v in value):  # a list of messages (the train's sanity warnings)
        return json.dumps([str(v) for v in value], ensure_ascii=False)
    values = np.asarray(value, dtype=float).ravel().tolist()
    return json.dumps([v if math.isfinite(v) else None for v in values], allow_nan=False)


def write_text(text: str, path) -> None:
    """Text (UTF-8) written all at once (:func:`atomic_write`).

    Parameters
    ----------
    text : str
    path : str or os.PathLike
    """
    atomic_write(path, text)
