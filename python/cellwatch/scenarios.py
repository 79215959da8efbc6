"""Where scenarios come from: the shipped ones (installed under share/cellwatch/scenarios, beside the
data directory) and configurations built in Python."""

import json
import os
import tempfile

from ._cellwatch import ConfigError, data_directory, load_scenario


def scenario_path(name):
    """The path of a shipped scenario ("paper_cell", "eight_sensors")."""
    return os.path.join(os.path.dirname(data_directory()), "scenarios", name + ".yaml")


def scenario_from_dict(config, name="config.yaml"):
    """A scenario from a dict with the YAML file's structure (README, "Scenario"). Errors name
    `name` as the file. Give files it names (URDF, meshes) as absolute paths: it is read from a
    temporary directory."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, name)
        with open(path, "w", encoding="utf-8") as f:
            json.dump(config, f)  # JSON is YAML
        try:
            return load_scenario(path)
        except ConfigError as e:
            raise ConfigError(str(e).replace(path, name)) from None
