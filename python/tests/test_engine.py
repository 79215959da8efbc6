"""The bindings against the command line: same scenario, same frames => the same report lines,
the same dumped geometry, the same error messages."""

import numpy as np
import pytest

import cellwatch

FRAMES = 2


def without_timings(line):
    return {k: v for k, v in line.items() if k != "stage_ms"}


@pytest.fixture(scope="module")
def python_run(paper_cell):
    scenario = cellwatch.load_scenario(paper_cell)
    engine = cellwatch.Engine(scenario, dump=True)
    sim = cellwatch.Simulation(scenario)
    return [engine.process(*sim.cycle(k)) for k in range(FRAMES)]


def test_report_equals_the_command_lines(python_run, paper_cell, cli, tmp_path):
    out = tmp_path / "run.jsonl"
    rc, _, err = cli("run", paper_cell, "--frames", FRAMES, "--report", out, "--dump", "--no-ground-truth")
    assert rc == 0, err
    lines = cellwatch.read_report(out)  # the meshes from the geometry file beside it
    assert len(lines) == FRAMES
    assert lines[0].pop("geometry") == "run.geom"
    for report, line in zip(python_run, lines):
        geometry = {k: line.pop(k) for k in ("fused_objects", "known_volumes", "safety_zones")}
        for k in ("closest_points", "cell"):  # the dump's viewer keys (the cell: first line only)
            line.pop(k, None)
        assert without_timings(report.to_dict()) == without_timings(line)
        assert set(report.keys()) == set(line.keys())
        assert report.min_distance == line["min_distance"] and report["safe"] == line["safe"]
        # Geometry as numpy arrays, equal to the dump's lists.
        for mine, theirs in zip(report.fused_objects, geometry["fused_objects"]):
            assert mine.vertices.dtype == np.float64 and mine.vertices.shape[1] == 3
            assert mine.faces.dtype == np.int32 and mine.faces.shape[1] == 3
            assert theirs["vertices"].dtype == np.float64 and theirs["faces"].dtype == np.int32
            np.testing.assert_array_equal(mine.vertices.view(np.uint64), theirs["vertices"].view(np.uint64))  # bit for bit
            np.testing.assert_array_equal(mine.faces, theirs["faces"])
            assert (mine.tuple, mine.cover, mine.group, mine.robot_piece) == (
                theirs["tuple"], theirs["cover"], theirs["group"], theirs["robot_piece"])
        for key in ("known_volumes", "safety_zones"):
            mine = getattr(report, key)
            assert len(mine) == len(geometry[key])
            for m, t in zip(mine, geometry[key]):
                np.testing.assert_array_equal(m.vertices.view(np.uint64), t["vertices"].view(np.uint64))
                np.testing.assert_array_equal(m.faces, t["faces"])


def test_counts_match_geometry(python_run):
    for r in python_run:
        assert len(r.fused_objects) == r.counts["fused"]
        assert len(r.known_volumes) == r.counts["known"]
        assert len(r.safety_zones) == r.counts["zones"]
        for m in r.safety_zones:
            assert m.faces.size > 0 and m.faces.min() >= 0 and m.faces.max() < len(m.vertices)


def test_any_float_layout_gives_the_same_cycle(paper_cell):
    """float32 C-order frames are used in place; other dtypes and strides are converted."""
    scenario = cellwatch.load_scenario(paper_cell)
    sim = cellwatch.Simulation(scenario)
    t, frames, q, la = sim.cycle(1)
    a = cellwatch.Engine(scenario).process(t, frames, q, la)
    converted = [np.asfortranarray(f.astype(np.float64)) for f in frames]
    b = cellwatch.Engine(scenario).process(t, converted, list(q), la.ravel())
    assert without_timings(a.to_dict()) == without_timings(b.to_dict())


def test_bad_input_is_an_unsafe_cycle_not_an_exception(paper_cell):
    scenario = cellwatch.load_scenario(paper_cell)
    engine = cellwatch.Engine(scenario)
    t, frames, q, la = cellwatch.Simulation(scenario).cycle(0)
    r = engine.process(t, [None, frames[1]], q, la)
    assert not r.safe and r.reason_code == "frame_missing"
    r = engine.process(t, [frames[0][:10], frames[1]], q, la)
    assert not r.safe and r.reason_code == "frame_size"
    r = engine.process(t, frames, q[:2], la)
    assert not r.safe and r.reason_code == "joint_state"
    r = engine.process(t, frames, q, la, timestamps=[t - 5.0, t])
    assert not r.safe and r.reason_code == "frame_stale"
    with pytest.raises(TypeError, match=r"frames\[0\]"):
        engine.process(t, ["not a frame", frames[1]], q, la)


def test_config_errors_carry_the_command_lines_message(paper_cell, cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    text = open(paper_cell, encoding="utf-8").read()
    assert "fov_deg: [40, 30.5]" in text
    bad.write_text(text.replace("fov_deg: [40, 30.5]", "fov_deg: [40]", 1))
    with pytest.raises(cellwatch.ConfigError) as e:
        cellwatch.load_scenario(str(bad))
    assert isinstance(e.value, ValueError)
    assert str(bad) in str(e.value) and "fov_deg" in str(e.value)
    rc, _, err = cli("run", bad, "--frames", 1)
    assert rc != 0 and str(e.value) in err


def test_scenario_from_dict_names_the_given_file():
    with pytest.raises(cellwatch.ConfigError, match=r"^mine\.yaml: "):
        cellwatch.scenario_from_dict({"sensors": "not a list"}, name="mine.yaml")
