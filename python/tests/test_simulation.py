"""Simulated frames as numpy arrays."""

import numpy as np

import cellwatch


def test_render_gives_each_sensors_image(paper_cell):
    scenario = cellwatch.load_scenario(paper_cell)
    sim = cellwatch.Simulation(scenario)
    t, depth, ids = sim.render(4, noise=False)
    assert t == scenario.frame_time(4) == 4 / scenario.rate_hz
    assert len(depth) == len(ids) == len(scenario.sensors)
    for d, i, s in zip(depth, ids, scenario.sensors):
        assert d.dtype == np.float32 and d.shape == (s["height"], s["width"])
        assert i.dtype == np.int32 and i.shape == d.shape
        hit = np.isfinite(d)  # the simulation's ids: the hit part, -1 exactly where depth is NaN
        assert hit.any() and np.all(i[hit] >= 0) and np.all(i[~hit] == -1)
        # Noise-free hits lie within the sensor's range.
        assert np.all((d[hit] >= s["min_range"] - 1e-4) & (d[hit] <= s["max_range"] + 1e-4))
    _, again, _ = sim.render(4, noise=False)
    for a, b in zip(depth, again):
        np.testing.assert_array_equal(a, b)
    _, noisy, _ = sim.render(4)
    assert any(not np.array_equal(a, b, equal_nan=True) for a, b in zip(depth, noisy))


def test_cycle_arguments_follow_the_robot(paper_cell):
    scenario = cellwatch.load_scenario(paper_cell)
    sim = cellwatch.Simulation(scenario)
    _, _, q0, la0 = sim.cycle(0)
    _, _, q1, _ = sim.cycle(15)
    assert q0.shape == (scenario.robot_dof,) and la0.ndim == 2 and la0.shape[1] == scenario.robot_dof
    assert not np.allclose(q0, q1)  # the trajectory moves the robot within a second


def test_cycle_carries_the_scenarios_faults():
    # soak_cell drops cam1's frames at 2.0-2.4 s and reports NaN joints at 6.0-6.2 s: the engine
    # must see a missing frame and a corrupted joint state, as `cellwatch run` gives them.
    scenario = cellwatch.load_scenario(cellwatch.scenario_path("soak_cell"))
    engine = cellwatch.Engine(scenario, threads=1)
    sim = cellwatch.Simulation(scenario)
    dropped = int(2.2 * scenario.rate_hz)
    t, frames, q, la = sim.cycle(dropped)
    assert frames[0] is not None and frames[1] is None
    report = engine.process(t, frames, q, la)
    assert not report.safe and report["reason_code"] == "frame_missing" and "cam1" in report.reason
    _, depth, ids = sim.render(dropped)
    assert depth[1] is None and ids[1].shape == depth[0].shape
    t, frames, q, la = sim.cycle(int(6.1 * scenario.rate_hz))
    assert np.isnan(q).any()
    report = engine.process(t, frames, q, la)
    assert not report.safe and report["reason_code"] == "joint_state"
    _, frames, q, _ = sim.cycle(int(1.0 * scenario.rate_hz))
    assert all(f is not None for f in frames) and np.isfinite(q).all()
