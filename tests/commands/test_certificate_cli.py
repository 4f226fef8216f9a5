"""The certificate file (docs/certificate.md): `mmpr-plan --certificate` writes it and
`mmpr-verify SCENARIO CSV --certificate FILE` re-checks it without any search.

Accepted: a mode-2 scenario and a cross-mode one with a switch, and another robot's. Rejected
with exit 1, the message naming the segment, the tile and the failed property: every tampering
below is one property of the file made false (a tile removed, half of them, a bound raised,
a rho box or a pose box shrunk, another plan's certificate or CSV, the robot changed, ...).
Exit 2: a file that is not a certificate, with the field named.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

import pytest
import yaml

from mmpr import plan as cli
from mmpr.verify import main as verify
from planner.edge.certificate_json import MAX_BYTES, read_certificate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
bites_recheck = pytest.mark.bites_recheck  # fails when the re-check accepts every file (tests/conftest.py)
FAILURE = re.compile(r"^certificate \S+: (?:certificate|segment (\d+)(?:, tile (\d+))?(?: \(t = (\S+) \.\. (\S+) s\))?)"
                     r": ([\w ]+): ")
"""mmpr-verify's line for a certificate that does not hold: segment, tile, time interval, property."""


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """name -> (scenario, CSV, certificate) written by mmpr-plan."""
    d = tmp_path_factory.mktemp("certified")
    out = {}
    for name in ("mode2-move", "mode2-to-mode3", "other-robot"):
        csv, cert = d / f"{name}.csv", d / f"{name}.certificate.json"
        assert cli.main([str(SCENARIOS / f"{name}.yaml"), "-o", str(csv), "--certificate", str(cert), "-q"]) == 0
        out[name] = (SCENARIOS / f"{name}.yaml", csv, cert)
    # rows 10 ms apart: the producer splits pieces, so tiles start inside them too
    coarse = d / "mode2-move-10ms.yaml"
    data = yaml.safe_load((SCENARIOS / "mode2-move.yaml").read_text())
    data["output"] = {"dt": 0.01}
    coarse.write_text(yaml.safe_dump(data))
    csv, cert = d / "coarse.csv", d / "coarse.certificate.json"
    assert cli.main([str(coarse), "-o", str(csv), "--certificate", str(cert), "-q"]) == 0
    out["mode2-move-10ms"] = (coarse, csv, cert)
    return out


def run(capsys, scenario, csv, cert) -> tuple[int, str, str]:
    status = verify([str(scenario), str(csv), "--certificate", str(cert)])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def failure(out: str) -> tuple[int | None, int | None, str]:
    """(segment, tile, property) of mmpr-verify's certificate line."""
    m = FAILURE.match(out.strip().splitlines()[-1])
    assert m, out
    seg, tile, _, _, prop = m.groups()
    return (None if seg is None else int(seg)), (None if tile is None else int(tile)), prop


# -- accepted ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["mode2-move", "mode2-to-mode3", "other-robot", "mode2-move-10ms"])
def test_the_certificate_mmpr_plan_writes_holds(written, capsys, name):
    scenario, csv, cert = written[name]
    status, out, _ = run(capsys, scenario, csv, cert)
    assert status == 0, out
    assert "certificate holds" in out
    doc = json.loads(cert.read_text())
    assert doc["csv"]["sha256"] == hashlib.sha256(csv.read_bytes()).hexdigest()
    modes = [s["mode"] for s in doc["segments"]]
    assert modes == ({"mode2-move": [2], "mode2-to-mode3": [2, 3], "other-robot": [2, 1], "mode2-move-10ms": [2]}[name])
    for s in doc["segments"]:  # the tiles cover the segment: the first starts at 0, the last ends at its end
        assert s["tiles"][0]["piece"] == 0 and s["tiles"][0]["s"][0] == 0.0
        assert len(s["junctions"]) == len(s["tiles"]) + 1
        assert s["rows"][1] - s["rows"][0] == s["tiles"][-1]["piece"] + 1


def test_the_csv_is_the_one_written_without_a_certificate(written, tmp_path):
    scenario, csv, _ = written["mode2-to-mode3"]
    plain = tmp_path / "plain.csv"
    assert cli.main([str(scenario), "-o", str(plain), "-q"]) == 0
    assert plain.read_bytes() == csv.read_bytes()


def test_a_certificate_read_back_is_the_one_written(written):
    from planner.edge.certificate_json import certificate_json_bytes
    _, _, cert = written["mode2-to-mode3"]
    assert certificate_json_bytes(read_certificate(cert)) == cert.read_bytes()


# -- rejected: exit 1, naming the segment, the tile and the property ---------------------------------
def _drop(doc, seg: int, tiles: list[int]):
    """Remove tiles (and the junction after each, so that the file stays well-formed)."""
    s = doc["segments"][seg]
    for k in sorted(tiles, reverse=True):
        del s["tiles"][k]
        del s["junctions"][k + 1]


def _tile(doc, seg=0, k=None):
    s = doc["segments"][seg]
    return s["tiles"][len(s["tiles"]) // 2 if k is None else k]


def _scale(vec, factor):
    return [x * factor for x in vec]


def _shift_pose(doc):
    t = _tile(doc, k=0)  # its enclosure moved off the row it starts at
    w = [h - lo for lo, h in zip(t["pose"]["lo"], t["pose"]["hi"])]
    t["pose"]["lo"] = [lo + 3 * d + 1e-6 for lo, d in zip(t["pose"]["lo"], w)]
    t["pose"]["hi"] = [h + 3 * d + 1e-6 for h, d in zip(t["pose"]["hi"], w)]


def _raise_bound(doc):
    b = _tile(doc)["bounds"]
    b["det_a_margin"] = b["det_a_margin"] * (1 + 1e-6)


def _shrink_rho(doc):
    t = _tile(doc)
    lo, hi = t["rho"]["lo"], t["rho"]["hi"]
    t["rho"]["hi"] = [h - 0.25 * (h - x) for x, h in zip(lo, hi)]


def _shrink_pose_box(doc):
    """Both boxes of the middle tile shrunk: the enclosure as in _shrink_enclosure, the box
    around its centre to 1e-3 of its radius."""
    _shrink_enclosure(doc)
    t = _tile(doc)
    t["pose"]["radius"] = _scale(t["pose"]["radius"], 1e-3)


def _shrink_enclosure(doc):
    """The side of the enclosure away from the row the tile starts at (the junction there) moved
    half-way to it: the row stays inside, the motion over the tile does not."""
    seg = doc["segments"][0]
    k = len(seg["tiles"]) // 2
    t, c = seg["tiles"][k], seg["junctions"][k]["centre"]
    for q, (lo, hi, x) in enumerate(zip(t["pose"]["lo"], t["pose"]["hi"], c)):
        if hi - x > x - lo:
            t["pose"]["hi"][q] = x + 0.5 * (hi - x)
        else:
            t["pose"]["lo"][q] = x - 0.5 * (x - lo)


def _move_junction(doc):
    """A junction's box moved off the branch by 100 of its radii (a smaller box there would still
    be a proof: the rho of a junction is a point)."""
    j = doc["segments"][0]["junctions"][5]
    j["centre"] = [c + 100 * r for c, r in zip(j["centre"], j["radius"])]


def _time_box(doc):
    t = _tile(doc)
    t["s"][1] = t["s"][1] * 0.75  # the next tile starts where this one ended before: a gap


def _late_start(doc):
    t = _tile(doc)
    t["s"][0] = t["s"][0] + 0.25 * (t["s"][1] - t["s"][0])


def _overlap(doc):
    """The middle tile made the second half of the piece before it, which the tile before covers."""
    k = len(doc["segments"][0]["tiles"]) // 2
    prev, t = _tile(doc, k=k - 1), _tile(doc, k=k)
    t["piece"] = prev["piece"]
    t["s"] = [0.5 * (prev["s"][0] + prev["s"][1]), prev["s"][1]]


def _reversed(doc):
    t = _tile(doc)
    t["s"] = [t["s"][1], t["s"][0]]


def _no_piece(doc):
    _tile(doc)["piece"] = 10**6


def _zero_radius(doc):
    _tile(doc)["pose"]["radius"][1] = 0.0


def _zero_junction(doc):
    doc["segments"][0]["junctions"][3]["radius"][0] = 0.0


def _robot(doc):
    doc["robot"]["d1"] = doc["robot"]["d1"] * (1 + 1e-12)


def _sigma(doc):
    doc["segments"][0]["sigma"][0] *= -1


def _aspect(doc):
    doc["segments"][0]["sign_f"][0] *= -1


def _margin(doc):
    doc["segments"][0]["eps_a"] *= 0.5


def _claim(doc):
    c = doc["segments"][0]["certified"]
    c["min_det_a"] = min(t["bounds"]["det_a_margin"] for t in doc["segments"][0]["tiles"]) * 1.01


def _claim_factor(doc):
    c = doc["segments"][0]["certified"]
    c["min_factor"][1] = min(t["bounds"]["aspect"][1] for t in doc["segments"][0]["tiles"]) * 1.01


def _bound_below_margin(doc):
    s = doc["segments"][0]
    s["eps_a"] = max(t["bounds"]["det_a_margin"] for t in s["tiles"]) * 2


def _tracking(doc):
    doc["tracking"] = 1e-3  # the stored rho boxes were proved for the CSV's own cubics only


def _geometry(doc):
    doc["geometry"]["l"] = 1e-2  # a robot known to 1 %: the nominal boxes prove nothing of it


def _rows(doc):
    doc["segments"][0]["rows"][1] -= 1


def _mode(doc):
    doc["segments"][0]["mode"] = 3


# name -> (tampering, the property named, its segment, whether a tile is named, words of the detail)
TAMPERS = {
    "half-the-tiles-removed": (lambda d: _drop(d, 0, list(range(1, len(d["segments"][0]["tiles"]), 2))),
                               "tiling", 0, True, "a gap between tiles 0 and 1"),
    "one-tile-removed": (lambda d: _drop(d, 0, [len(d["segments"][0]["tiles"]) // 2]), "tiling", 0, True, "a gap"),
    "first-tile-removed": (lambda d: _drop(d, 0, [0]), "tiling", 0, True, "not at the segment's start"),
    "last-tile-removed": (lambda d: _drop(d, 0, [len(d["segments"][0]["tiles"]) - 1]), "tiling", 0, True,
                          "does not end at the segment's end"),
    "time-box-starts-late": (_late_start, "tiling", 0, True, "a gap"),
    "time-boxes-overlap": (_overlap, "tiling", 0, True, "an overlap"),
    "time-box-reversed": (_reversed, "tiling", 0, True, "is not inside its piece"),
    "no-such-piece": (_no_piece, "tiling", 0, True, "does not exist"),
    "bound-raised": (_raise_bound, "det_a_margin", 0, True, "is above the recomputed one"),
    "bound-below-the-margin": (_bound_below_margin, "det_a_margin", 0, True, "does not prove"),
    "segment-claims-more": (_claim, "det_a_margin", 0, False, "more than its tiles' least lower bound"),
    "segment-claims-more-of-a-factor": (_claim_factor, "aspect", 0, False, "more than its tiles' least"),
    "rho-box-shrunk": (_shrink_rho, "rho box", 0, True, "is not inside the tile's rho box"),
    "pose-box-shrunk": (_shrink_pose_box, "pose", 0, True, "Krawczyk's test does not prove"),
    "pose-box-of-radius-0": (_zero_radius, "pose", 0, True, "radius is not positive"),
    "pose-enclosure-shrunk": (_shrink_enclosure, "pose", 0, True, "enclosure"),
    "pose-enclosure-off-the-row": (_shift_pose, "rows", 0, True, "is not inside the tile's boxes"),
    "junction-box-moved": (_move_junction, "junction", 0, True, "Krawczyk's test does not prove"),
    "junction-box-of-radius-0": (_zero_junction, "junction", 0, True, "is not a box"),
    "geometry-changed": (_robot, "robot", None, False, "is not the scenario's"),
    "working-mode-changed": (_sigma, "working_mode", 0, False, "is not the scenario's"),
    "aspect-changed": (_aspect, "aspect", 0, False, "is not the det A factor signs"),
    "margin-lowered": (_margin, "margins", 0, False, "below the scenario's"),
    "tracking-bound": (_tracking, "rho box", 0, True, "is not inside the tile's rho box"),
    "geometry-uncertain": (_geometry, "pose", 0, True, "Krawczyk's test does not prove"),
    "rows-of-another-run": (_rows, "segment", 0, False, "is not the rows'"),
    "mode-changed": (_mode, "segment", 0, False, "is not the rows'"),
}


@bites_recheck
@pytest.mark.parametrize("case", TAMPERS)
def test_a_tampered_certificate_is_rejected(written, capsys, tmp_path, case):
    tamper, prop, seg, named_tile, words = TAMPERS[case]
    scenario, csv, cert = written["mode2-to-mode3"]
    doc = json.loads(cert.read_text())
    tamper(doc)
    bad = tmp_path / "tampered.json"
    bad.write_text(json.dumps(doc))
    status, out, err = run(capsys, scenario, csv, bad)
    assert status == 1, out + err
    s, tile, named = failure(out)
    assert named == prop, out
    assert s == seg and (tile is not None) == named_tile, out
    assert words in out, out


def test_a_smaller_box_around_the_centre_is_still_a_proof(written, capsys, tmp_path):
    """The re-check proves each tile on its enclosure first (one Krawczyk iteration): a pose box
    of the producer's that is shrunk changes nothing there, and the certificate still holds."""
    scenario, csv, cert = written["mode2-to-mode3"]
    doc = json.loads(cert.read_text())
    t = _tile(doc)
    t["pose"]["radius"] = _scale(t["pose"]["radius"], 1e-3)
    smaller = tmp_path / "smaller.json"
    smaller.write_text(json.dumps(doc))
    status, out, _ = run(capsys, scenario, csv, smaller)
    assert status == 0, out


@bites_recheck
def test_mode_2_half_the_boxes_removed_or_another_csv(written, capsys, tmp_path):
    """The issue's demonstration: mode2-move's certificate holds; with half its boxes removed, or
    with another scenario's rows, exit 1."""
    scenario, csv, cert = written["mode2-move"]
    assert run(capsys, scenario, csv, cert)[0] == 0
    doc = json.loads(cert.read_text())
    _drop(doc, 0, list(range(0, len(doc["segments"][0]["tiles"]), 2)))
    half = tmp_path / "half.json"
    half.write_text(json.dumps(doc))
    status, out, _ = run(capsys, scenario, csv, half)
    assert status == 1 and failure(out)[:3] == (0, 0, "tiling"), out
    # the tile named is the first one left, the second row interval: 1 to 2 ms
    t0, t1 = (float(x) for x in FAILURE.match(out.strip()).group(3, 4))
    assert (t0, t1) == pytest.approx((0.001, 0.002), abs=1e-12), out
    status, out, _ = run(capsys, SCENARIOS / "mode2-to-mode3.yaml", written["mode2-to-mode3"][1], cert)
    assert status == 1 and failure(out)[2] == "csv", out


@bites_recheck
def test_several_scenarios_write_their_certificates_in_a_directory(tmp_path, capsys):
    names = ("mode3-move", "mode4-move")
    out, certs = tmp_path / "csv", tmp_path / "certs"
    assert cli.main([*(str(SCENARIOS / f"{n}.yaml") for n in names), "-o", str(out), "--certificate",
                     str(certs), "-q"]) == 0
    for n in names:
        status, text, _ = run(capsys, SCENARIOS / f"{n}.yaml", out / f"{n}.csv", certs / f"{n}.certificate.json")
        assert status == 0, text
    status, text, _ = run(capsys, SCENARIOS / "mode3-move.yaml", out / "mode3-move.csv",
                          certs / "mode4-move.certificate.json")
    assert status == 1 and failure(text)[2] == "csv", text


@bites_recheck
def _inner(doc) -> int:
    """The first tile that starts inside its piece (the producer split the piece there)."""
    return next(k for k, t in enumerate(doc["segments"][0]["tiles"]) if t["s"][0] > 0)


def _inner_overlap(doc):
    t = doc["segments"][0]["tiles"][_inner(doc)]
    t["s"][0] = 0.5 * t["s"][0]


def _inner_gap(doc):
    k = _inner(doc)
    doc["segments"][0]["tiles"][k - 1]["s"][1] *= 0.9


def _inner_junction(doc):
    j = doc["segments"][0]["junctions"][_inner(doc)]
    j["centre"] = [c + 100 * r for c, r in zip(j["centre"], j["radius"])]


@bites_recheck
@pytest.mark.parametrize("tamper,prop,words", [(_inner_overlap, "tiling", "an overlap"),
                                               (_inner_gap, "tiling", "a gap"),
                                               (_inner_junction, "junction", "does not prove")])
def test_tiles_inside_a_piece_are_checked_too(written, capsys, tmp_path, tamper, prop, words):
    scenario, csv, cert = written["mode2-move-10ms"]
    doc = json.loads(cert.read_text())
    assert _inner(doc) > 0
    tamper(doc)
    bad = tmp_path / "inner.json"
    bad.write_text(json.dumps(doc))
    status, out, _ = run(capsys, scenario, csv, bad)
    assert status == 1 and failure(out)[2] == prop and words in out, out


@bites_recheck
def test_another_scenarios_csv_is_rejected(written, capsys):
    scenario, _, cert = written["mode2-move"]
    _, other_csv, _ = written["mode2-to-mode3"]
    # the rows of mode2-to-mode3 against its own scenario, with mode2-move's certificate
    status, out, _ = run(capsys, SCENARIOS / "mode2-to-mode3.yaml", other_csv, cert)
    assert status == 1 and failure(out)[2] == "csv", out
    del scenario


@bites_recheck
def test_another_scenarios_certificate_is_rejected_also_with_the_digest_forged(written, capsys, tmp_path):
    scenario, csv, _ = written["mode2-move"]
    _, _, other = written["mode2-to-mode3"]
    status, out, _ = run(capsys, scenario, csv, other)
    assert status == 1 and failure(out)[2] == "csv", out
    # with the digest and the row count made this CSV's, the boxes themselves do not fit it
    doc = json.loads(other.read_text())
    doc["csv"] = {"sha256": hashlib.sha256(csv.read_bytes()).hexdigest(),
                  "rows": len(csv.read_text().splitlines()) - 1}
    forged = tmp_path / "forged.json"
    forged.write_text(json.dumps(doc))
    status, out, _ = run(capsys, scenario, csv, forged)
    assert status == 1 and failure(out)[2] == "segments", out  # two segments for the rows' one
    doc["segments"] = doc["segments"][:1]
    forged.write_text(json.dumps(doc))
    status, out, _ = run(capsys, scenario, csv, forged)
    assert status == 1 and failure(out)[:2] == (0, None) and failure(out)[2] in ("segment", "aspect"), out
    doc["segments"][0]["rows"] = [0, len(csv.read_text().splitlines()) - 2]
    doc["segments"][0]["t"] = [0.0, float(csv.read_text().splitlines()[-1].split(",")[0])]
    with open(SCENARIOS / "mode2-move.yaml"):
        pass
    forged.write_text(json.dumps(doc))
    status, out, _ = run(capsys, scenario, csv, forged)
    assert status == 1, out  # the boxes of another motion: not this one's rows, cubics or aspect
    assert failure(out)[2] in ("aspect", "tiling", "rho box", "rows"), out


@bites_recheck
def test_another_robots_certificate_is_rejected(written, capsys, tmp_path):
    """other-robot's certificate, its digest and rows forged to mode2-move's CSV: the robot differs."""
    scenario, csv, _ = written["mode2-move"]
    doc = json.loads(written["other-robot"][2].read_text())
    doc["csv"] = {"sha256": hashlib.sha256(csv.read_bytes()).hexdigest(),
                  "rows": len(csv.read_text().splitlines()) - 1}
    forged = tmp_path / "robot.json"
    forged.write_text(json.dumps(doc))
    status, out, _ = run(capsys, scenario, csv, forged)
    assert status == 1 and failure(out)[2] == "robot", out


# -- unreadable: exit 2, naming the field --------------------------------------------------------------
def _delete(path):
    def edit(doc):
        obj = doc
        for key in path[:-1]:
            obj = obj[key]
        del obj[path[-1]]
    return edit


def _set(path, value):
    def edit(doc):
        obj = doc
        for key in path[:-1]:
            obj = obj[key]
        obj[path[-1]] = value
    return edit


MALFORMED = {
    "missing-segments": (_delete(["segments"]), "segments: missing"),
    "missing-rho-of-a-tile": (_delete(["segments", 0, "tiles", 3, "rho"]), "segments[0].tiles[3].rho: missing"),
    "missing-robot-length": (_delete(["robot", "l"]), "robot.l: missing"),
    "a-number-as-text": (_set(["segments", 1, "tiles", 2, "pose", "radius", 1], "1e-6"),
                         "segments[1].tiles[2].pose.radius[1]: expected a number"),
    "a-bool-for-a-number": (_set(["segments", 0, "tiles", 0, "s", 0], False),
                            "segments[0].tiles[0].s[0]: expected a number"),
    "short-vector": (_set(["segments", 0, "tiles", 1, "rho", "lo"], [0.1, 0.2]),
                     "segments[0].tiles[1].rho.lo: expected a list of 3 numbers"),
    "junctions-not-one-more": (lambda d: d["segments"][0]["junctions"].pop(), "segments[0].junctions: expected"),
    "other-format": (_set(["format"], "something-else"), "format: expected 'mmpr-certificate'"),
    "other-version": (_set(["version"], 99), "version: expected 1"),
    "bad-digest": (_set(["csv", "sha256"], "xyz"), "csv.sha256: expected 64 lowercase hex digits"),
    "bad-mode": (_set(["segments", 0, "mode"], 7), "segments[0].mode: must be one of"),
    "bad-sign": (_set(["segments", 0, "sigma"], [1, 0, 1]), "segments[0].sigma: entries must be 1 or -1"),
    "a-tile-not-an-object": (_set(["segments", 0, "tiles", 4], [0, 1]), "segments[0].tiles[4]: expected a JSON object"),
    "a-list-for-the-robot": (_set(["robot"], [0.5, 1.0, 0.1, 0.1, 1.0]), "robot: expected a JSON object"),
    "negative-half-width": (_set(["geometry", "d2"], -1.0), "geometry.d2: a half-width must be >= 0"),
}


@pytest.mark.parametrize("case", MALFORMED)
def test_a_malformed_certificate_is_exit_2_naming_the_field(written, capsys, tmp_path, case):
    edit, message = MALFORMED[case]
    scenario, csv, cert = written["mode2-to-mode3"]
    doc = json.loads(cert.read_text())
    edit(doc)
    bad = tmp_path / "malformed.json"
    bad.write_text(json.dumps(doc))
    status, out, err = run(capsys, scenario, csv, bad)
    assert status == 2 and out == "", out + err
    assert message in err, err


@pytest.mark.parametrize("content", [b"", b"{\"format\": ", b"[1, 2", b"[1, 2]", b"\xff\xfe", b"NaN",
                                     b'{"format": "mmpr-certificate", "version": 1, "tracking": NaN}'])
def test_a_file_that_is_not_json_is_exit_2(written, capsys, tmp_path, content):
    scenario, csv, _ = written["mode2-move"]
    bad = tmp_path / "bad.json"
    bad.write_bytes(content)
    status, out, err = run(capsys, scenario, csv, bad)
    assert status == 2 and out == "" and "--certificate" in err and str(bad) in err, err


def test_an_unreadable_or_huge_file_is_exit_2(written, capsys, tmp_path):
    scenario, csv, _ = written["mode2-move"]
    status, _, err = run(capsys, scenario, csv, tmp_path / "missing.json")
    assert status == 2 and "cannot read" in err
    status, _, err = run(capsys, scenario, csv, tmp_path)  # a directory
    assert status == 2 and "cannot read" in err
    status, _, err = run(capsys, scenario, csv, Path("/dev/zero"))  # endless: not read at all
    assert status == 2 and "not a regular file" in err
    huge = tmp_path / "huge.json"
    with open(huge, "wb") as f:  # sparse: nothing is written to the disk
        f.truncate(MAX_BYTES + 1)
    status, _, err = run(capsys, scenario, csv, huge)
    assert status == 2 and "more than the" in err, err


# -- mmpr-plan --certificate ---------------------------------------------------------------------------
def test_rows_that_are_not_certified_get_no_certificate_and_nothing_is_written(tmp_path, monkeypatch, capsys):
    """Also with --allow-uncertified: there is no proof to write, so neither file is written."""
    from planner.checks.verification import Verification, Violation
    real = cli._verify_written

    def unproved(robot, request, traj, certify, dt, **kw):
        found = real(robot, request, traj, certify, dt, **kw)
        return Verification([Violation("certificate", 0, 0.25, 0.0, 0.0, "not certified: a stand-in")],
                            found.segments, True)

    monkeypatch.setattr(cli, "_verify_written", unproved)
    csv, cert = tmp_path / "s.csv", tmp_path / "s.certificate.json"
    status = cli.main([str(SCENARIOS / "mode2-move.yaml"), "-o", str(csv), "--certificate", str(cert),
                       "--allow-uncertified"])
    err = capsys.readouterr().err
    assert status == cli.EXIT_NO_MOTION, err
    assert "--certificate: the rows are not certified" in err and "a stand-in" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_the_certificate_of_a_csv_on_stdout_is_of_those_bytes(tmp_path, capsysbinary):
    cert = tmp_path / "c.json"
    assert cli.main([str(SCENARIOS / "mode3-move.yaml"), "-o", "-", "--certificate", str(cert), "-q"]) == 0
    out = capsysbinary.readouterr().out
    assert out.startswith(b"t,segment,mode")
    assert json.loads(cert.read_text())["csv"]["sha256"] == hashlib.sha256(out).hexdigest()


def test_the_certificate_and_the_csv_may_not_be_one_file(tmp_path, capsys):
    target = tmp_path / "same.json"
    status = cli.main([str(SCENARIOS / "mode3-move.yaml"), "-o", str(target), "--certificate", str(target)])
    assert status == cli.EXIT_INVALID and "would both write" in capsys.readouterr().err
    assert not target.exists()


def test_rows_without_boxes_to_write_are_exit_3_and_nothing_written(tmp_path, monkeypatch, capsys):
    def refused(*args):
        raise ValueError("verification: segment 1 has no boxes (a stand-in)")

    monkeypatch.setattr(cli, "_certificate_file", refused)
    csv, cert = tmp_path / "s.csv", tmp_path / "c.json"
    assert cli.main([str(SCENARIOS / "mode3-move.yaml"), "-o", str(csv), "--certificate", str(cert)]) == \
        cli.EXIT_NO_MOTION
    assert "--certificate: verification: segment 1 has no boxes" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


# -- under uncertainty (the scenario's `uncertainty`) ---------------------------------------------------
@bites_recheck
def test_the_certificate_under_the_scenarios_uncertainty_holds_and_a_nominal_one_does_not(tmp_path, capsys):
    """mode2-uncertain's certificate records its box of lengths and tracking band and holds; the
    same rows with a certificate proved for the nominal robot (the scenario without its
    `uncertainty`) are refused: the file proves less than the scenario asks."""
    uncertain = SCENARIOS / "mode2-uncertain.yaml"
    csv, cert = tmp_path / "u.csv", tmp_path / "u.json"
    assert cli.main([str(uncertain), "-o", str(csv), "--certificate", str(cert), "-q"]) == 0
    doc = json.loads(cert.read_text())
    assert doc["tracking"] == 1e-4 and all(w == 1e-4 for w in doc["geometry"].values()), doc.keys()
    status, out, _ = run(capsys, uncertain, csv, cert)
    assert status == 0, out
    nominal = tmp_path / "nominal.yaml"
    data = yaml.safe_load(uncertain.read_text())
    del data["uncertainty"]
    nominal.write_text(yaml.safe_dump(data))
    csv2, cert2 = tmp_path / "n.csv", tmp_path / "n.json"
    assert cli.main([str(nominal), "-o", str(csv2), "--certificate", str(cert2), "-q"]) == 0
    assert csv2.read_bytes() == csv.read_bytes()  # the same rows, proved for less
    status, out, _ = run(capsys, uncertain, csv, cert2)
    assert status == 1, out
