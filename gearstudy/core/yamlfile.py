"""Reading a YAML file a user wrote (a train file, a pair file): one clear error for every way it
can be wrong, before any of it is used.

The file must exist and be a regular file of at most :data:`MAX_BYTES`, UTF-8 text, valid YAML
(an error gives line and column) with no key given twice in one mapping, and a mapping at the top
whose keys are allowed; the top-level keys are checked on the text before the whole file is
parsed, so a large file with a wrong key fails at once.

Imports only :mod:`gearstudy.core.errors` (and PyYAML).
"""
from __future__ import annotations

import re
import stat
from pathlib import Path

import yaml

from gearstudy.core.errors import InputError

# a train file of a real gearbox with its auxiliaries (dozens of meshes) is tens of kB; 4 MiB holds
# a 10 000-mesh chain and keeps a wrong file from taking minutes and gigabytes before its error
MAX_BYTES = 4 * 1024 * 1024
_TOP_KEY = re.compile(r"^([A-Za-z_][\w.-]*)\s*:(?:\s|$)", re.MULTILINE)


class UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml: 10× faster to read
    """YAML loader that refuses a key given twice in one mapping (PyYAML keeps the last)."""


def _unique_mapping(loader, node, deep=False):
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise InputError(f"line {key_node.start_mark.line + 1}: key {key!r} is given twice")
        seen.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep)


UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)


def _yaml_problem(exc: yaml.MarkedYAMLError) -> str:
    """'did not find expected ',' at line 2, column 1 (while parsing a flow mapping from line 1, column 9)'."""
    def at(mark):
        return f"line {mark.line + 1}, column {mark.column + 1}"

    text = f"{exc.problem or 'a syntax error'}" + (f" at {at(exc.problem_mark)}" if exc.problem_mark else "")
    if exc.context:
        text += f" ({exc.context}" + (f" from {at(exc.context_mark)}" if exc.context_mark else "") + ")"
    return text


def read_mapping(path, what: str, allowed=None) -> dict:
    """The top-level mapping of a YAML file, checked.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What the file is, as the error messages name it (``"train file"``); they go on with the
        file's name.
    allowed : iterable of str, optional
        The allowed top-level keys (checked first on the text, then on the parsed mapping).

    Returns
    -------
    dict

    Raises
    ------
    InputError
        The file does not exist, is a directory or not a regular file, is larger than
        :data:`MAX_BYTES`, is not UTF-8 text, is not valid YAML (line and column given), gives a
        key twice in one mapping, is not a mapping, or has a top-level key not in ``allowed``.
    """
    path = Path(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise InputError(f"{what} {str(path)!r} does not exist") from None
    except OSError as exc:
        raise InputError(f"{what} {str(path)!r} cannot be read ({exc.strerror})") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError(f"{what} {str(path)!r} is a directory, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{what} {str(path)!r} is not a regular file")
    if info.st_size > MAX_BYTES:
        raise InputError(f"{what} {path.name}: {info.st_size} bytes: allowed <= {MAX_BYTES} bytes "
                         f"({MAX_BYTES // 1024 // 1024} MiB)")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} {path.name}: not a text file (UTF-8): byte 0x{raw[exc.start]:02x} at offset "
                         f"{exc.start}") from None
    if "\0" in text:
        raise InputError(f"{what} {path.name}: not a text file (a NUL byte at offset {text.index(chr(0))})")
    if allowed is not None:
        for match in _TOP_KEY.finditer(text):
            if match.group(1) not in allowed:
                line = text.count("\n", 0, match.start()) + 1
                raise InputError(f"{what} {path.name}: line {line}: {match.group(1)}: unknown key: allowed "
                                 f"{', '.join(allowed)}")
    try:
        data = yaml.load(text, Loader=UniqueKeyLoader)
    except InputError as exc:
        raise InputError(f"{what} {path.name}: {exc}") from None
    except yaml.MarkedYAMLError as exc:
        raise InputError(f"{what} {path.name}: not valid YAML: {_yaml_problem(exc)}") from None
    except yaml.YAMLError as exc:
        raise InputError(f"{what} {path.name}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if not isinstance(data, dict):
        raise InputError(f"{what} {path.name}: the file must be a mapping of keys"
                         + (f" ({', '.join(allowed)})" if allowed is not None else "")
                         + f", got {type(data).__name__}")
    if allowed is not None:
        unknown = sorted(set(map(str, data)) - set(allowed))
        if unknown:
            raise InputError(f"{what} {path.name}: {unknown[0]}: unknown key: allowed {', '.join(allowed)}")
    return data
