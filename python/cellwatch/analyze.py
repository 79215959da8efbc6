"""Offline analysis of a cellwatch run: where and why pseudo-objects and stops occur.

    python3 -m cellwatch.analyze REPORT.jsonl --out DIR [--scenario CELL.yaml]
    python3 -m cellwatch.analyze --scenario CELL.yaml --frames 40 [--start K] --out DIR

reads a JSON Lines report written by `cellwatch run --dump` (or runs the scenario itself with the
`cellwatch` command, ground truth on, and analyses that) and writes PNGs and one self-contained
HTML page (index.html, the pictures embedded as data URIs) with:
  - pseudo-objects per cycle and their volume (the dump's per-object `class`, ground truth);
  - top-view and side-view heat maps of where pseudo-objects and stops occurred, over the cell's
    layout (clip box, S and sensors with --scenario; else the bounds of the geometry);
  - which sensors' segments make the explained pseudo-objects (the report's `explain` entries);
  - stops split by cause (the report's `stop_cause`, decided by the command line: ground truth
    when present);
  - the paper's Fig. 5: stage times and minimum distance over time, the true distance beside it.
The numbers are also in the page as JSON (<script id="numbers">), for tools and tests.
"""

import argparse
import base64
import html
import io
import json
import os
import shutil
import subprocess
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.path import Path  # noqa: E402

from .geometry import read_report  # noqa: E402

# The report's stop causes grouped as the issue names them.
CAUSE_GROUPS = {
    "true_object": "true object",
    "pseudo_object": "pseudo-object",
    "beyond_range": "no-reading pixels",
    "nearer_than_min": "no-reading pixels",
    "no_reading": "no-reading pixels",
    "in_front_of_box": "occluder in front of the box",
    "boundary_specks": "noise specks",
    "robot_adjacent": "robot-adjacent leftover",
    "robot_blind_spot": "blind spot at the robot",
    "unknown_object": "unknown object (no ground truth)",
}
STAGES = ["zones", "virtual", "sensors", "known", "fusion", "distance", "explain", "velocity"]
HEAT_CELL = 0.05  # metres per heat-map cell


def polytope_volume(vertices, faces):
    """Volume of a convex polytope given as triangles: tetrahedra from an interior point (the
    vertices' mean), so the faces' orientation does not matter."""
    v = np.asarray(vertices, dtype=float).reshape(-1, 3)
    f = np.asarray(faces, dtype=int).reshape(-1, 3)
    if len(v) < 4 or len(f) == 0:
        return 0.0
    c = v.mean(axis=0)
    a, b, d = v[f[:, 0]] - c, v[f[:, 1]] - c, v[f[:, 2]] - c
    return float(np.abs(np.einsum("ij,ij->i", a, np.cross(b, d))).sum() / 6.0)


def hull_2d(points):
    """Convex hull of 2-D points (monotone chain), counter-clockwise."""
    p = sorted(set(map(tuple, np.round(np.asarray(points, dtype=float), 9))))
    if len(p) < 3:
        return np.array(p)

    def half(pts):
        out = []
        for q in pts:
            while len(out) >= 2 and np.cross(np.subtract(out[-1], out[-2]), np.subtract(q, out[-2])) <= 0:
                out.pop()
            out.append(q)
        return out

    lower, upper = half(p), half(reversed(p))
    return np.array(lower[:-1] + upper[:-1])


class Grid:
    """A heat-map grid over two world axes (0: x, 1: y, 2: z)."""

    def __init__(self, lo, hi, axes, cell=HEAT_CELL):
        self.axes = axes
        self.lo = np.array([lo[a] for a in axes])
        self.hi = np.array([hi[a] for a in axes])
        self.cell = cell
        self.shape = tuple(np.maximum(1, np.ceil((self.hi - self.lo) / cell).astype(int)))
        self.counts = np.zeros(self.shape[::-1])  # rows: second axis

    def footprint(self, vertices):
        """Cells whose centres lie in the projection of a convex polytope."""
        mask = np.zeros(self.counts.shape, dtype=bool)
        pts = np.asarray(vertices, dtype=float).reshape(-1, 3)[:, self.axes]
        if len(pts) == 0:
            return mask
        h = hull_2d(pts)
        i0 = np.clip(np.floor((pts.min(axis=0) - self.lo) / self.cell).astype(int), 0, np.array(self.shape) - 1)
        i1 = np.clip(np.ceil((pts.max(axis=0) - self.lo) / self.cell).astype(int), 0, np.array(self.shape) - 1)
        xs = self.lo[0] + (np.arange(i0[0], i1[0] + 1) + 0.5) * self.cell
        ys = self.lo[1] + (np.arange(i0[1], i1[1] + 1) + 0.5) * self.cell
        gx, gy = np.meshgrid(xs, ys)
        centres = np.column_stack([gx.ravel(), gy.ravel()])
        if len(h) >= 3:
            inside = Path(h).contains_points(centres).reshape(gx.shape)
        else:  # a degenerate projection (a vertical sliver): its bounding cells
            inside = np.ones(gx.shape, dtype=bool)
        mask[i0[1]:i1[1] + 1, i0[0]:i1[0] + 1] = inside
        return mask


def layout_from_scenario(path):
    """Clip box, S (its vertices) and sensors of a scenario, through the bindings."""
    import cellwatch

    scenario = cellwatch.load_scenario(path)
    engine = cellwatch.Engine(scenario)
    space_vertices, _ = engine.surveilled_space
    lo, hi = scenario.clip_box
    return {"clip_box": (np.array(lo), np.array(hi)), "space": np.asarray(space_vertices),
            "sensors": [(s["name"], np.array(s["origin"])) for s in scenario.sensors]}


def layout_from_report(lines):
    """Without a scenario: the bounds of everything the dump holds."""
    pts = [np.asarray(m["vertices"], dtype=float).reshape(-1, 3)
           for line in lines for key in ("fused_objects", "safety_zones") for m in line.get(key, [])]
    pts = np.vstack(pts) if pts else np.zeros((1, 3))
    return {"clip_box": (pts.min(axis=0), pts.max(axis=0)), "space": None, "sensors": []}


def classes_of(line):
    return [o.get("class", "unknown") for o in line.get("fused_objects", [])]


def analyze(lines, layout):
    """Every number of the page, and the series and grids the pictures are drawn from."""
    lo, hi = layout["clip_box"]
    pad = 0.2
    lo, hi = np.minimum(lo, hi) - pad, np.maximum(lo, hi) + pad
    for _, origin in layout["sensors"]:
        lo, hi = np.minimum(lo, origin - pad), np.maximum(hi, origin + pad)
    top_pseudo, top_stops = Grid(lo, hi, [0, 1]), Grid(lo, hi, [0, 1])
    side_pseudo, side_stops = Grid(lo, hi, [0, 2]), Grid(lo, hi, [0, 2])

    times, pseudo, volume, adjacent, min_d, true_d = [], [], [], [], [], []
    stages = {s: [] for s in STAGES}
    causes, occlusion = {}, {}
    dumped = all("fused_objects" in line for line in lines)
    for line in lines:
        times.append(line["time"])
        cls = classes_of(line)
        objects = line.get("fused_objects", [])
        pseudo.append(line.get("pseudo_objects"))
        adjacent.append(line.get("robot_adjacent"))
        volume.append(sum(polytope_volume(o["vertices"], o["faces"]) for o, c in zip(objects, cls) if c == "pseudo"))
        top = np.zeros(top_pseudo.counts.shape, dtype=bool)
        side = np.zeros(side_pseudo.counts.shape, dtype=bool)
        for o, c in zip(objects, cls):
            if c == "pseudo":
                top |= top_pseudo.footprint(o["vertices"])
                side |= side_pseudo.footprint(o["vertices"])
        top_pseudo.counts += top  # cycles with a pseudo-object over the cell
        side_pseudo.counts += side
        collision = line.get("collision")
        if collision is not None and 0 <= collision["object"] < len(objects):
            o = objects[collision["object"]]
            top_stops.counts += top_stops.footprint(o["vertices"])
            side_stops.counts += side_stops.footprint(o["vertices"])
        if not line["safe"]:
            key = line.get("stop_cause") or line.get("reason_code") or "unknown"
            group = CAUSE_GROUPS.get(key, key.replace("_", " "))
            causes[group] = causes.get(group, 0) + 1
        # The explained objects that hold nothing (ground truth): which sensors' segments make them.
        for entry in (collision, line.get("closest")):
            ex = (entry or {}).get("explain")
            if not ex or ex.get("truth") != "pseudo":
                continue
            for s in ex["segments"]:
                per = occlusion.setdefault(str(s["sensor"]), {})
                per[s["kind"]] = per.get(s["kind"], 0) + 1
        min_d.append(line["min_distance"] if line["safe"] else 0.0)
        true_d.append(line.get("true_distance"))
        for s in STAGES:
            stages[s].append(line["stage_ms"].get(s, 0.0))

    n = len(lines)
    truth = [p for p in pseudo if p is not None]
    numbers = {
        "cycles": n,
        "unsafe": sum(1 for line in lines if not line["safe"]),
        "collisions": sum(1 for line in lines if line.get("collision") is not None),
        "pseudo_per_cycle": float(np.mean(truth)) if truth else None,
        "cycles_with_pseudo": sum(1 for p in truth if p > 0),
        "robot_adjacent_per_cycle": float(np.mean([a for a in adjacent if a is not None])) if truth else None,
        "pseudo_volume_per_cycle_m3": float(np.mean(volume)) if dumped and n else None,
        "stops_by_cause": dict(sorted(causes.items(), key=lambda kv: -kv[1])),
        "pseudo_members_by_sensor": occlusion,
        "mean_stage_ms": {s: float(np.mean(v)) if v else 0.0 for s, v in stages.items()},
        "ground_truth": bool(truth),
        "geometry": dumped,
    }
    series = {"time": np.array(times), "pseudo": np.array([np.nan if p is None else p for p in pseudo], dtype=float),
              "volume": np.array(volume), "min_distance": np.array([np.nan if d is None else d for d in min_d], dtype=float),
              "true_distance": np.array([np.nan if d is None else d for d in true_d], dtype=float),
              "stages": {s: np.array(v) for s, v in stages.items()}}
    grids = {"top_pseudo": top_pseudo, "side_pseudo": side_pseudo, "top_stops": top_stops, "side_stops": side_stops}
    return numbers, series, grids


def _layout_overlay(ax, layout, axes):
    lo, hi = layout["clip_box"]
    a, b = axes
    ax.add_patch(plt.Rectangle((lo[a], lo[b]), hi[a] - lo[a], hi[b] - lo[b], fill=False, ec="grey", lw=1,
                               label="clip box"))
    if layout["space"] is not None and len(layout["space"]) >= 3:
        h = hull_2d(layout["space"][:, axes])
        ax.fill(h[:, 0], h[:, 1], fill=False, ec="royalblue", lw=1, label="S")
    for name, origin in layout["sensors"]:
        ax.plot(origin[a], origin[b], "ko", ms=4)
        ax.annotate(name, (origin[a], origin[b]), xytext=(4, 4), textcoords="offset points", fontsize=7)


def _heat(path, grid, layout, title, cycles):
    fig, ax = plt.subplots(figsize=(6, 5 if grid.axes[1] == 1 else 3.5))
    share = grid.counts / max(cycles, 1)
    im = ax.imshow(np.ma.masked_equal(share, 0), origin="lower", cmap="magma_r", vmin=0, vmax=max(share.max(), 1e-9),
                   extent=(grid.lo[0], grid.hi[0], grid.lo[1], grid.hi[1]), interpolation="nearest")
    _layout_overlay(ax, layout, grid.axes)
    fig.colorbar(im, ax=ax, label="share of cycles")
    names = "xyz"
    ax.set_xlabel(f"{names[grid.axes[0]]} (m)")
    ax.set_ylabel(f"{names[grid.axes[1]]} (m)")
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def write_pictures(out, numbers, series, grids, layout):
    """The PNGs; returns their file names with captions, in page order."""
    pictures = []
    t = series["time"]

    fig, ax = plt.subplots(2, 1, figsize=(7, 4.5), sharex=True)
    ax[0].step(t, series["pseudo"], where="mid", color="darkviolet")
    ax[0].set_ylabel("pseudo-objects")
    ax[1].step(t, series["volume"] * 1e3, where="mid", color="darkviolet")
    ax[1].set_ylabel("their volume (litres)")
    ax[1].set_xlabel("time (s)")
    fig.suptitle("Pseudo-objects per cycle (ground truth)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pseudo_rate.png"), dpi=90)
    plt.close(fig)
    pictures.append(("pseudo_rate.png", "Pseudo-objects per cycle and their volume."))

    n = numbers["cycles"]
    for key, file, title in (("top_pseudo", "heat_pseudo_top.png", "Where pseudo-objects occurred, top view"),
                             ("side_pseudo", "heat_pseudo_side.png", "Where pseudo-objects occurred, side view"),
                             ("top_stops", "heat_stops_top.png", "Where the colliding objects were, top view"),
                             ("side_stops", "heat_stops_side.png", "Where the colliding objects were, side view")):
        _heat(os.path.join(out, file), grids[key], layout, title, n)
        pictures.append((file, title + " (share of cycles per 5 cm cell)."))

    fig, ax = plt.subplots(1, 2, figsize=(9, 3.5))
    causes = numbers["stops_by_cause"]
    ax[0].barh(list(causes.keys())[::-1] or ["none"], list(causes.values())[::-1] or [0], color="indianred")
    ax[0].set_xlabel("unsafe cycles")
    ax[0].set_title("Stops by cause", fontsize=9)
    occ = numbers["pseudo_members_by_sensor"]
    names = [name for name, _ in layout["sensors"]]
    kinds = sorted({k for per in occ.values() for k in per})
    sensors = sorted(occ.keys(), key=int)
    bottom = np.zeros(len(sensors))
    for k in kinds:
        v = np.array([occ[s].get(k, 0) for s in sensors], dtype=float)
        ax[1].bar([names[int(s)] if int(s) < len(names) else f"sensor {s}" for s in sensors], v, bottom=bottom, label=k)
        bottom += v
    ax[1].set_title("Members of explained pseudo-objects, by kind", fontsize=9)
    if kinds:
        ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "causes.png"), dpi=90)
    plt.close(fig)
    pictures.append(("causes.png", "Stops by cause; the sensors' segments behind the explained pseudo-objects."))

    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax[0].stackplot(t, *[series["stages"][s] for s in STAGES], labels=STAGES)
    ax[0].set_ylabel("stage time (ms)")
    ax[0].legend(fontsize=6, ncol=4, loc="upper left")
    ax[1].plot(t, series["min_distance"], label="reported minimum distance (0: unsafe)")
    if np.isfinite(series["true_distance"]).any():
        ax[1].plot(t, series["true_distance"], "--", label="true distance (ground truth)")
    ax[1].set_ylabel("distance (m)")
    ax[1].set_xlabel("time (s)")
    ax[1].legend(fontsize=7)
    fig.suptitle("Fig. 5 of the paper: computation time and minimum distance over time", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5.png"), dpi=90)
    plt.close(fig)
    pictures.append(("fig5.png", "Stage times and minimum distance over time (the paper's Fig. 5)."))
    return pictures


def _fmt(v):
    if v is None:
        return "n/a"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def write_page(out, source, numbers, pictures):
    rows = [("cycles", numbers["cycles"]), ("unsafe cycles", numbers["unsafe"]), ("collisions", numbers["collisions"]),
            ("pseudo-objects per cycle", numbers["pseudo_per_cycle"]),
            ("cycles with a pseudo-object", numbers["cycles_with_pseudo"]),
            ("pseudo-object volume per cycle (m³)", numbers["pseudo_volume_per_cycle_m3"]),
            ("robot-adjacent leftovers per cycle", numbers["robot_adjacent_per_cycle"])]
    rows += [(f"stops: {k}", v) for k, v in numbers["stops_by_cause"].items()]
    rows += [(f"mean {k} ms", v) for k, v in numbers["mean_stage_ms"].items()]
    table = "\n".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(_fmt(v))}</td></tr>" for k, v in rows)
    figures = []
    for file, caption in pictures:
        with open(os.path.join(out, file), "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        figures.append(f'<figure><img alt="{html.escape(file)}" src="data:image/png;base64,{data}">'
                       f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    numbers_json = json.dumps(numbers).replace("</", "<\\/")  # no end tag inside the script
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>cellwatch analysis: {html.escape(source)}</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:1em auto}}td{{padding:0 1em}}img{{max-width:100%}}</style>
</head><body>
<h1>cellwatch analysis</h1><p>{html.escape(source)}</p>
<table>
{table}
</table>
{"".join(figures)}
<script type="application/json" id="numbers">{numbers_json}</script>
</body></html>
"""
    path = os.path.join(out, "index.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write(page)
    return path


def run_scenario(scenario, frames, start, out):
    """Runs the scenario with the command line (ground truth and stop causes on) into out/report.jsonl."""
    exe = os.environ.get("CELLWATCH_EXE") or shutil.which("cellwatch")
    if not exe:
        raise SystemExit("cellwatch.analyze: no `cellwatch` command on PATH (or CELLWATCH_EXE) to run the scenario")
    report = os.path.join(out, "report.jsonl")
    cmd = [exe, "run", scenario, "--dump", "--report", report, "--start", str(start)]
    if frames:
        cmd += ["--frames", str(frames)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return report


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m cellwatch.analyze", description=__doc__.split("\n\n")[0])
    p.add_argument("report", nargs="?", help="JSON Lines report of `cellwatch run --dump`")
    p.add_argument("--out", required=True, help="directory for the PNGs and index.html")
    p.add_argument("--scenario", help="the cell's scenario: its layout under the heat maps; without a report, run it")
    p.add_argument("--frames", type=int, default=0, help="frames to run (with --scenario and no report)")
    p.add_argument("--start", type=int, default=0, help="first frame to run (with --scenario and no report)")
    a = p.parse_args(argv)
    if not a.report and not a.scenario:
        p.error("give a report or --scenario")
    os.makedirs(a.out, exist_ok=True)
    report = a.report or run_scenario(a.scenario, a.frames, a.start, a.out)
    lines = read_report(report)
    if not lines:
        raise SystemExit(f"cellwatch.analyze: {report}: no cycles")
    layout = layout_from_scenario(a.scenario) if a.scenario else layout_from_report(lines)
    numbers, series, grids = analyze(lines, layout)
    pictures = write_pictures(a.out, numbers, series, grids, layout)
    page = write_page(a.out, report, numbers, pictures)
    print(f"{report}: {numbers['cycles']} cycles, {numbers['unsafe']} unsafe; "
          f"pseudo-objects per cycle {_fmt(numbers['pseudo_per_cycle'])}; stops by cause "
          + (", ".join(f"{k} {v}" for k, v in numbers["stops_by_cause"].items()) or "none") + f" -> {page}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
