"""cellwatch for Python: scenarios, their simulation and the surveillance engine.

    import cellwatch
    scenario = cellwatch.load_scenario(cellwatch.scenario_path("paper_cell"))
    engine = cellwatch.Engine(scenario)
    sim = cellwatch.Simulation(scenario)
    report = engine.process(*sim.cycle(0))      # time, frames, q_now, lookahead
    report.safe, report.min_distance, report.fused_objects[0].vertices

Depth frames are numpy float32 arrays (h, w) in each sensor's convention, used without a copy
when C-contiguous float32. The report has the keys of the JSON Lines report (README, "Report");
cellwatch.read_report(path) reads a report file, a dump's geometry file included.
"""

from ._cellwatch import ConfigError, Engine, Scenario, Simulation, data_directory, load_scenario
from .geometry import GeometryError, GeometryFile, read_report
from .report import FusedObject, Mesh, Report
from .scenarios import scenario_from_dict, scenario_path

__all__ = [
    "ConfigError", "Engine", "FusedObject", "GeometryError", "GeometryFile", "Mesh", "Report", "Scenario", "Simulation",
    "data_directory", "load_scenario", "read_report", "scenario_from_dict", "scenario_path",
]
