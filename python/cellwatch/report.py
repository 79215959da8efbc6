"""One cycle's report: the engine's JSON line (its keys, values as json.loads gives them) with the
geometry as numpy arrays."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Mesh:
    """A convex polytope in the world frame: vertices (n, 3) float64 metres, triangles (m, 3) int32."""

    vertices: np.ndarray
    faces: np.ndarray


@dataclass(frozen=True)
class FusedObject:
    """A fused object with its provenance (the keys of the dump's fused_objects)."""

    mesh: Mesh
    tuple: list  # per sensor, the index of its shadow hull (-1: none, a cover)
    cover: bool
    group: bool
    robot_piece: bool

    @property
    def vertices(self):
        return self.mesh.vertices

    @property
    def faces(self):
        return self.mesh.faces


class Report:
    """report["min_distance"] or report.min_distance: every key of the JSON line; fused_objects,
    known_volumes and safety_zones (the dump's keys) as FusedObject / Mesh lists."""

    def __init__(self, line, fused_objects, known_volumes, safety_zones):
        self._line = line
        self.fused_objects = [FusedObject(Mesh(*o.pop("mesh")), **o) for o in fused_objects]
        self.known_volumes = [Mesh(*m) for m in known_volumes]
        self.safety_zones = [Mesh(*m) for m in safety_zones]

    def __getitem__(self, key):
        return self._line[key]

    def __getattr__(self, key):
        try:
            return self.__dict__["_line"][key]
        except KeyError:
            raise AttributeError(f"report has no key {key!r}") from None

    def __contains__(self, key):
        return key in self._line

    def keys(self):
        return self._line.keys()

    def to_dict(self):
        """The JSON line as a dict (no geometry)."""
        return dict(self._line)

    def __repr__(self):
        verdict = "safe" if self._line["safe"] else f"UNSAFE ({self._line['reason']})"
        return (f"<cellwatch.Report frame {self._line['frame']} t={self._line['time']:.3f} {verdict} "
                f"min_distance={self._line['min_distance']} fused={len(self.fused_objects)}>")
