"""cellwatch.analyze on a short stretch of the paper cell (20 cycles while the worker is near the
robot, 8 in a Debug build): its PNGs are valid pictures, its HTML page is self-contained (every picture a data URI of
the file beside it), and the page's numbers are the report's, recomputed here from the lines."""

import base64
import html.parser
import json
import os
import re

import numpy as np
import pytest

import cellwatch
from cellwatch import analyze

# Frames 250-259 are stops, most of them by the worker (a true object).
START, FRAMES = (248, 8) if os.environ.get("CELLWATCH_DEBUG_BUILD") else (240, 20)
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def analysed(paper_cell, cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("analysis")
    report = out / "run.jsonl"
    rc, _, err = cli("run", paper_cell, "--start", START, "--frames", FRAMES, "--dump", "--report", report)
    assert rc == 0, err
    assert analyze.main([str(report), "--out", str(out), "--scenario", paper_cell]) == 0
    lines = cellwatch.read_report(report)
    return out, lines


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.cells, self.scripts, self._script, self._cell = [], [], {}, None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a["src"])
        if tag == "script":
            self._script = a.get("id")
            self.scripts[self._script] = ""
        if tag == "td":
            self._cell = ""

    def handle_endtag(self, tag):
        if tag == "script":
            self._script = None
        if tag == "td":
            self.cells.append(self._cell)
            self._cell = None

    def handle_data(self, data):
        if self._script is not None:
            self.scripts[self._script] += data
        if self._cell is not None:
            self._cell += data


def png_size(data):
    assert data[:8] == PNG
    assert data[12:16] == b"IHDR"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_pictures_are_valid_pngs(analysed):
    out, _ = analysed
    import matplotlib.image

    files = sorted(p.name for p in out.glob("*.png"))
    for name in ("pseudo_rate.png", "heat_pseudo_top.png", "heat_pseudo_side.png", "heat_stops_top.png",
                 "heat_stops_side.png", "causes.png", "fig5.png"):
        assert name in files
        w, h = png_size((out / name).read_bytes())
        assert w > 100 and h > 100
        img = matplotlib.image.imread(out / name)  # decodes: the file is whole
        assert img.shape[:2] == (h, w)


def test_page_is_self_contained_and_its_numbers_are_the_reports(analysed):
    out, lines = analysed
    text = (out / "index.html").read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    page = Page()
    page.feed(text)
    # Every picture embedded, byte for byte the file beside the page.
    files = {p.name: p.read_bytes() for p in out.glob("*.png")}
    assert len(page.images) == len(files)
    for src in page.images:
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1]) in files.values()
    numbers = json.loads(page.scripts["numbers"])

    # The report, recounted.
    assert numbers["cycles"] == len(lines) == FRAMES
    unsafe = [line for line in lines if not line["safe"]]
    assert numbers["unsafe"] == len(unsafe) > 0
    assert numbers["collisions"] == sum(line["collision"] is not None for line in lines)
    pseudo = [line["pseudo_objects"] for line in lines]
    assert numbers["pseudo_per_cycle"] == pytest.approx(np.mean(pseudo))
    assert numbers["cycles_with_pseudo"] == sum(p > 0 for p in pseudo)
    assert numbers["robot_adjacent_per_cycle"] == pytest.approx(np.mean([line["robot_adjacent"] for line in lines]))
    # One classification: the dump's per-object classes count what the report's counts say.
    for line in lines:
        classes = [o["class"] for o in line["fused_objects"]]
        assert classes.count("pseudo") == line["pseudo_objects"]
        assert classes.count("robot_adjacent") == line["robot_adjacent"]
    # Stops by cause: every unsafe cycle once, by the report's stop_cause.
    assert sum(numbers["stops_by_cause"].values()) == len(unsafe)
    true_stops = sum(line["stop_cause"] == "true_object" for line in unsafe)
    assert numbers["stops_by_cause"].get("true object", 0) == true_stops > 0  # the worker at the conveyor
    for stage, mean in numbers["mean_stage_ms"].items():
        assert mean == pytest.approx(np.mean([line["stage_ms"][stage] for line in lines]))
    # The pseudo-objects' volume against qhull's (scipy), where it is installed.
    spatial = pytest.importorskip("scipy.spatial")
    volumes = [sum(spatial.ConvexHull(np.array(o["vertices"])).volume for o in line["fused_objects"]
                   if o["class"] == "pseudo") for line in lines]
    assert numbers["pseudo_volume_per_cycle_m3"] == pytest.approx(np.mean(volumes), rel=1e-6)
    # The table shows the same numbers.
    cells = dict(zip(page.cells[0::2], page.cells[1::2]))
    assert cells["cycles"] == str(FRAMES)
    assert cells["unsafe cycles"] == str(len(unsafe))
    assert float(cells["pseudo-objects per cycle"]) == pytest.approx(np.mean(pseudo), rel=1e-3)
    assert re.fullmatch(r"\d+", cells["stops: true object"]) and int(cells["stops: true object"]) == true_stops


def test_polytope_volume_is_exact_for_boxes_in_any_orientation():
    rng = np.random.default_rng(12)
    for _ in range(50):
        size = rng.uniform(0.01, 2.0, 3)
        corners = np.array([[(i >> k) & 1 for k in range(3)] for i in range(8)], dtype=float) * size
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        v = corners @ q.T + rng.normal(size=3)
        # The 12 triangles of the box, each in a random orientation.
        quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
        faces = []
        for a, b, c, d in quads:
            for tri in ((a, b, c), (a, c, d)):
                faces.append(tri if rng.random() < 0.5 else tri[::-1])
        assert analyze.polytope_volume(v, faces) == pytest.approx(np.prod(size), rel=1e-9)
