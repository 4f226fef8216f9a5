"""The certificate file (JSON), both ways: `certificate_json_bytes` renders a
`planner.checks.certificate_file.CertificateFile`, `read_certificate` reads one back and refuses,
naming the field, whatever is not one. The format: docs/certificate.md.

Floats are written with `repr` (JSON's own, the shortest text that reads back to the same
double), so a file read back holds exactly the boxes and bounds written; NaN and infinities are
refused both ways. The bytes are written atomically with the other outputs
(`planner.edge.writers.atomic_write_many`).
"""

from __future__ import annotations

import json
import math
import os
import stat
from itertools import chain
from pathlib import Path

import numpy as np

from kinematics import MODE_NUMBERS, Mode

from planner.checks.certificate_file import FORMAT, LENGTHS, VERSION, CertificateFile, SegmentCertificate
from planner.checks.certify import Tiles
from planner.model.properties import KINEMATIC_BOUNDS

MAX_BYTES = 256 * 2**20
"""Largest certificate file read (bytes): about 250 000 tiles, some 4 minutes of motion at 1 ms."""


class CertificateFileError(ValueError):
    """An unreadable certificate file: the message names the file and the field."""


# -- writing -------------------------------------------------------------------------------------------
def _floats(a) -> list:
    return np.asarray(a, dtype=float).tolist()


def _segment(sc: SegmentCertificate) -> dict:
    T = sc.tiles
    # whole columns to Python lists at once (per-tile conversions cost more than the JSON)
    cols = [_floats(x) for x in (T.rho_lo, T.rho_hi, T.centre, T.radius, T.pose_lo, T.pose_hi)]
    names = [row.check.value for row in KINEMATIC_BOUNDS]
    bounds = [_floats(T.bounds[row.check]) for row in KINEMATIC_BOUNDS]
    tiles = [{"piece": k, "s": [a, b], "rho": {"lo": rl, "hi": rh},
              "pose": {"centre": c, "radius": r, "lo": pl, "hi": ph},
              "bounds": dict(zip(names, bs))}
             for k, a, b, rl, rh, c, r, pl, ph, *bs in zip(T.piece.tolist(), _floats(T.s0), _floats(T.s1), *cols,
                                                             *bounds)]
    return {"index": sc.index, "mode": int(sc.mode), "sigma": [int(x) for x in sc.sigma],
            "sign_f": [int(x) for x in sc.sign_f], "eps_a": sc.eps_a, "eps_b": sc.eps_b,
            "t": [sc.t0, sc.t1], "rows": [sc.first_row, sc.last_row],
            "certified": {"min_det_a": sc.min_det_a, "min_det_b": sc.min_det_b, "min_factor": _floats(sc.min_factor)},
            "tiles": tiles,
            "junctions": [{"centre": c, "radius": r} for c, r in zip(_floats(T.junction_centre),
                                                                    _floats(T.junction_radius))]}


def certificate_json_bytes(cert: CertificateFile) -> bytes:
    """The certificate file: one JSON object (docs/certificate.md), floats by repr, '\\n' at the
    end. ValueError when a number is not finite (there is no such certificate)."""
    doc = {"format": FORMAT, "version": VERSION,
           "robot": dict(zip(LENGTHS, _floats(cert.lengths))),
           "geometry": dict(zip(LENGTHS, _floats(cert.halfwidth))),
           "tracking": float(cert.tracking),
           "csv": {"sha256": cert.csv_sha256, "rows": cert.csv_rows},
           "segments": [_segment(sc) for sc in cert.segments]}
    try:
        text = json.dumps(doc, allow_nan=False, separators=(",", ":"))
    except ValueError as exc:
        raise ValueError(f"certificate: a number is not finite ({exc})") from None
    return (text + "\n").encode("ascii")


# -- reading -------------------------------------------------------------------------------------------
class _Bad(Exception):
    """A field that is not what the format says: its path and what was expected."""


def _get(obj, key, where: str):
    if not isinstance(obj, dict):
        raise _Bad(f"{where or 'the file'}: expected a JSON object")
    if key not in obj:
        raise _Bad(f"{where}.{key}: missing" if where else f"{key}: missing")
    return obj[key]


def _number(x, where: str, *, integer: bool = False) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or (integer and not isinstance(x, int)):
        raise _Bad(f"{where}: expected {'an integer' if integer else 'a number'}, got {json.dumps(x)[:40]}")
    if not math.isfinite(x):
        raise _Bad(f"{where}: not finite")
    return x


def _vector(x, n: int | None, where: str, *, integer: bool = False) -> np.ndarray:
    if not isinstance(x, list) or (n is not None and len(x) != n):
        raise _Bad(f"{where}: expected a list of {n if n is not None else 'some'} numbers")
    return np.array([_number(v, f"{where}[{q}]", integer=integer) for q, v in enumerate(x)], dtype=float)


def _column(items: list, path: tuple, shape: tuple, where: str, fmt: str) -> np.ndarray:
    """items[k][path...] for every k as one float array (len(items), *shape), fast; on anything
    unexpected, the first bad field by a walk (`fmt` names item k: fmt.format(k))."""
    try:
        vals = []
        for it in items:
            for key in path:
                it = it[key]
            vals.append(it)
        numbers = {int, float}  # exactly: a bool or a string of digits is no number here
        typed = (set(map(type, vals)) <= numbers if not shape else
                 set(map(type, vals)) <= {list} and set(map(type, chain.from_iterable(vals))) <= numbers)
        arr = np.array(vals, dtype=float) if typed else None
        if arr is not None and arr.shape == (len(items), *shape) and np.all(np.isfinite(arr)):
            return arr
    except (KeyError, TypeError, ValueError, IndexError):
        pass
    for k, it in enumerate(items):  # the slow walk: which field is wrong
        at = fmt.format(k)
        for key in path:
            it = _get(it, key, at)
            at = f"{at}.{key}"
        if shape:
            _vector(it, shape[0], at)
        else:
            _number(it, at)
    raise _Bad(f"{where}: inconsistent")  # pragma: no cover - the walk finds it


def _segment_of(d, s: int) -> SegmentCertificate:
    at = f"segments[{s}]"
    if not isinstance(d, dict):
        raise _Bad(f"{at}: expected an object")
    mode = int(_number(_get(d, "mode", at), f"{at}.mode", integer=True))
    if mode not in MODE_NUMBERS:
        raise _Bad(f"{at}.mode: must be one of {', '.join(map(str, MODE_NUMBERS))}, got {mode}")
    sigma = _vector(_get(d, "sigma", at), 3, f"{at}.sigma", integer=True)
    sign_f = _vector(_get(d, "sign_f", at), None, f"{at}.sign_f", integer=True)
    for name, vec in (("sigma", sigma), ("sign_f", sign_f)):
        if not np.all(np.isin(vec, (1, -1))):
            raise _Bad(f"{at}.{name}: entries must be 1 or -1")
    t = _vector(_get(d, "t", at), 2, f"{at}.t")
    rows = _vector(_get(d, "rows", at), 2, f"{at}.rows", integer=True)
    cert = _get(d, "certified", at)
    k = sign_f.size
    mins = (_number(_get(cert, "min_det_a", f"{at}.certified"), f"{at}.certified.min_det_a"),
            _number(_get(cert, "min_det_b", f"{at}.certified"), f"{at}.certified.min_det_b"),
            _vector(_get(cert, "min_factor", f"{at}.certified"), k, f"{at}.certified.min_factor"))
    tiles = _get(d, "tiles", at)
    if not isinstance(tiles, list) or not tiles:
        raise _Bad(f"{at}.tiles: expected a non-empty list")
    junctions = _get(d, "junctions", at)
    if not isinstance(junctions, list) or len(junctions) != len(tiles) + 1:
        raise _Bad(f"{at}.junctions: expected a list of {len(tiles) + 1} (one more than the tiles)")
    tf = at + ".tiles[{}]"
    col = (lambda path, shape: _column(tiles, path, shape, f"{at}.tiles", tf))
    piece = col(("piece",), ())
    if np.any(piece != np.round(piece)):
        q = int(np.argmax(piece != np.round(piece)))
        raise _Bad(f"{tf.format(q)}.piece: expected an integer")
    s01 = col(("s",), (2,))
    bounds = {}
    for row in KINEMATIC_BOUNDS:
        width = 3 if row.sign.value == "sigma" else k
        bounds[row.check] = col(("bounds", row.check.value), (width,) if row.per_factor else ())
    jf = at + ".junctions[{}]"
    return SegmentCertificate(
        index=int(_number(_get(d, "index", at), f"{at}.index", integer=True)), mode=Mode(mode), sigma=sigma,
        sign_f=sign_f, eps_a=_number(_get(d, "eps_a", at), f"{at}.eps_a"),
        eps_b=_number(_get(d, "eps_b", at), f"{at}.eps_b"), t0=float(t[0]), t1=float(t[1]),
        first_row=int(rows[0]), last_row=int(rows[1]), min_det_a=float(mins[0]), min_det_b=float(mins[1]),
        min_factor=mins[2],
        tiles=Tiles(piece=piece.astype(int), s0=s01[:, 0].copy(), s1=s01[:, 1].copy(),
                    rho_lo=col(("rho", "lo"), (3,)), rho_hi=col(("rho", "hi"), (3,)),
                    centre=col(("pose", "centre"), (3,)), radius=col(("pose", "radius"), (3,)),
                    pose_lo=col(("pose", "lo"), (3,)), pose_hi=col(("pose", "hi"), (3,)), bounds=bounds,
                    junction_centre=_column(junctions, ("centre",), (3,), f"{at}.junctions", jf),
                    junction_radius=_column(junctions, ("radius",), (3,), f"{at}.junctions", jf)))


def _reject_constant(name: str):
    raise _Bad(f"{name} is not a JSON number (NaN and infinities are refused)")


def certificate_of_json(doc) -> CertificateFile:
    """The certificate a parsed JSON document holds; CertificateFileError naming the field."""
    try:
        fmt = _get(doc, "format", "")
        if fmt != FORMAT:
            raise _Bad(f"format: expected {FORMAT!r}, got {json.dumps(fmt)[:40]}")
        version = _get(doc, "version", "")
        if version != VERSION:
            raise _Bad(f"version: expected {VERSION}, got {json.dumps(version)[:40]} (a reader of another "
                       "version of mmpr)")
        robot, geometry = _get(doc, "robot", ""), _get(doc, "geometry", "")
        lengths = np.array([_number(_get(robot, n, "robot"), f"robot.{n}") for n in LENGTHS])
        halfwidth = np.array([_number(_get(geometry, n, "geometry"), f"geometry.{n}") for n in LENGTHS])
        if np.any(halfwidth < 0):
            raise _Bad(f"geometry.{LENGTHS[int(np.argmax(halfwidth < 0))]}: a half-width must be >= 0")
        tracking = _number(_get(doc, "tracking", ""), "tracking")
        if tracking < 0:
            raise _Bad("tracking: must be >= 0")
        csv = _get(doc, "csv", "")
        digest = _get(csv, "sha256", "csv")
        if not (isinstance(digest, str) and len(digest) == 64 and all(c in "0123456789abcdef" for c in digest)):
            raise _Bad("csv.sha256: expected 64 lowercase hex digits")
        rows = int(_number(_get(csv, "rows", "csv"), "csv.rows", integer=True))
        segments = _get(doc, "segments", "")
        if not isinstance(segments, list) or not segments:
            raise _Bad("segments: expected a non-empty list")
        return CertificateFile(lengths, halfwidth, float(tracking), digest, rows,
                               tuple(_segment_of(d, s) for s, d in enumerate(segments)))
    except _Bad as exc:
        raise CertificateFileError(str(exc)) from None


def read_certificate(path: str | Path, max_bytes: int = MAX_BYTES) -> CertificateFile:
    """The certificate file at `path`; CertificateFileError (naming the file and the field) when
    it cannot be read, is larger than max_bytes, is not JSON, or is not a certificate."""
    path = Path(path)
    try:
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            raise CertificateFileError(f"{path}: cannot read: not a regular file")
        size = info.st_size
        if size > max_bytes:
            raise CertificateFileError(f"{path}: {size} bytes, more than the {max_bytes} a certificate may have")
        with open(path, "rb") as f:
            data = f.read(max_bytes + 1)
    except OSError as exc:
        raise CertificateFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if len(data) > max_bytes:  # grew since the stat, or not a regular file
        raise CertificateFileError(f"{path}: more than the {max_bytes} bytes a certificate may have")
    try:
        doc = json.loads(data.decode("utf-8"), parse_constant=_reject_constant)
    except _Bad as exc:
        raise CertificateFileError(f"{path}: {exc}") from None
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise CertificateFileError(f"{path}: not JSON: {exc}") from None
    try:
        return certificate_of_json(doc)
    except CertificateFileError as exc:
        raise CertificateFileError(f"{path}: {exc}") from None
