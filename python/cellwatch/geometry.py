"""The geometry file of a report written with --dump (README "The geometry file").

    lines = cellwatch.read_report("out/run.jsonl")      # every mesh as numpy arrays
    lines[5]["safety_zones"][0]["vertices"]              # (n, 3) float64, metres, world frame

The report's meshes refer to arrays of `run.geom` beside it by id (the first line's "geometry"
names the file); each distinct array is stored once. Layout, little-endian: the magic
b"CWGEOM\\0\\0", uint32 version (1), uint32 0; then blocks numbered from 0 in file order: uint32
kind (1: vertices, 2: faces), uint32 count, count x 3 float64 or count x 3 uint32, zero-padded
to a multiple of 8 bytes.
"""

import json
import os
import struct

import numpy as np

MAGIC = b"CWGEOM\0\0"
VERSION = 1
VERTICES, FACES = 1, 2
_KIND_NAMES = {VERTICES: "vertices", FACES: "faces"}
_MESH_LISTS = ("fused_objects", "known_volumes", "safety_zones")


class GeometryError(ValueError):
    """A geometry file that cannot be read, or a report that refers to what it does not hold."""


class GeometryFile:
    """The blocks of a geometry file, mapped (not read into memory): vertices(i), faces(i)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        size = os.path.getsize(self.path)
        if size < 16:
            raise GeometryError(f"{self.path}: not a cellwatch geometry file (no CWGEOM header)")
        self._data = np.memmap(self.path, dtype=np.uint8, mode="r")
        buf = self._data
        if bytes(buf[:8]) != MAGIC:
            raise GeometryError(f"{self.path}: not a cellwatch geometry file (no CWGEOM header)")
        (version,) = struct.unpack_from("<I", buf, 8)
        if version != VERSION:
            raise GeometryError(f"{self.path}: geometry file version {version}, this cellwatch reads version {VERSION}")
        self._blocks = []  # (kind, count, payload offset)
        at = 16
        while at < size:
            if size - at < 8:
                raise GeometryError(f"{self.path}: truncated block header at byte {at}")
            kind, count = struct.unpack_from("<II", buf, at)
            if kind not in _KIND_NAMES:
                raise GeometryError(f"{self.path}: block {len(self._blocks)} at byte {at} has the unknown kind {kind}")
            payload = count * 3 * (8 if kind == VERTICES else 4)
            end = at + 8 + (payload + 7) // 8 * 8
            if end > size:
                raise GeometryError(f"{self.path}: block {len(self._blocks)} at byte {at} runs past the end of the "
                                    f"file ({size} bytes)")
            self._blocks.append((kind, count, at + 8))
            at = end

    def __len__(self):
        return len(self._blocks)

    def _block(self, i, kind):
        if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < len(self._blocks):
            raise GeometryError(f"{self.path}: no block {i!r} (the file has {len(self._blocks)})")
        k, count, offset = self._blocks[i]
        if k != kind:
            raise GeometryError(f"{self.path}: block {i} holds {_KIND_NAMES[k]}, not {_KIND_NAMES[kind]}")
        return count, offset

    def vertices(self, i):
        """(n, 3) float64, a read-only view of the file."""
        count, offset = self._block(i, VERTICES)
        return np.frombuffer(self._data, dtype="<f8", count=count * 3, offset=offset).reshape(count, 3)

    def faces(self, i):
        """(m, 3) int32 vertex indices of triangles."""
        count, offset = self._block(i, FACES)
        return np.frombuffer(self._data, dtype="<u4", count=count * 3, offset=offset).reshape(count, 3).astype(np.int32)


def _resolve(mesh, geometry, cache, where):
    """The mesh dict with "vertices" and "faces" as arrays (ids looked up, inline lists kept as lists)."""
    v, f = mesh.get("vertices"), mesh.get("faces")
    if not isinstance(v, int) and not isinstance(f, int):
        return
    if geometry is None:
        raise GeometryError(f"{where}: the mesh refers to a geometry file, but the report's first line names none")
    for key, ident, read in (("vertices", v, geometry.vertices), ("faces", f, geometry.faces)):
        if (key, ident) not in cache:  # the ids repeat from cycle to cycle: one array each
            cache[key, ident] = read(ident)
        mesh[key] = cache[key, ident]


def read_report(path):
    """The report's lines as dicts. A report written with --dump has its meshes' vertices (n, 3)
    float64 and faces (m, 3) int32 looked up in its geometry file; a report with the arrays inline
    (before the geometry file) keeps them as lists."""
    path = os.fspath(path)
    with open(path, encoding="utf-8") as f:
        lines = [json.loads(line) for line in f if line.strip()]
    geometry, cache = None, {}
    for n, line in enumerate(lines, 1):
        where = f"{path}:{n}"
        if geometry is None and "geometry" in line:
            geometry = GeometryFile(os.path.join(os.path.dirname(path), line["geometry"]))
        for key in _MESH_LISTS:
            for i, m in enumerate(line.get(key) or []):
                _resolve(m, geometry, cache, f"{where}: {key}[{i}]")
        cell = line.get("cell")
        if cell:
            _resolve(cell["surveilled_space"], geometry, cache, f"{where}: cell.surveilled_space")
            for s in cell.get("sensors", []):
                _resolve(s["frustum"], geometry, cache, f"{where}: cell.sensors.{s.get('name', '?')}.frustum")
    return lines
