"""The geometry file of a dump, read by cellwatch.read_report: a file written here from the
README's description of the format, reports referring to it, and damaged files refused."""

import json
import struct

import numpy as np
import pytest

import cellwatch

BOX = np.array([[x, y, z] for x in (0.0, 1.5) for y in (0.0, 2.25) for z in (-0.125, 3.0)])
TRIANGLES = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])


def block(kind, array, fmt):
    payload = array.astype(fmt).tobytes()
    return struct.pack("<II", kind, len(array)) + payload + b"\0" * (-len(payload) % 8)


def geometry_bytes(version=1):
    # Block 0: the box's vertices; 1: its triangles (an odd count x 3 x 4 bytes: padded); 2: three vertices.
    return (b"CWGEOM\0\0" + struct.pack("<II", version, 0) + block(1, BOX, "<f8") + block(2, TRIANGLES[:11], "<u4")
            + block(1, BOX[:3], "<f8"))


def test_a_file_written_from_the_format_reads_back(tmp_path):
    (tmp_path / "r.geom").write_bytes(geometry_bytes())
    g = cellwatch.GeometryFile(tmp_path / "r.geom")
    assert len(g) == 3
    np.testing.assert_array_equal(g.vertices(0), BOX)
    assert g.faces(1).dtype == np.int32
    np.testing.assert_array_equal(g.faces(1), TRIANGLES[:11])
    np.testing.assert_array_equal(g.vertices(2), BOX[:3])
    with pytest.raises(cellwatch.GeometryError, match=r"block 1 holds faces, not vertices"):
        g.vertices(1)
    with pytest.raises(cellwatch.GeometryError, match=r"no block 3 \(the file has 3\)"):
        g.faces(3)


def test_reports_refer_to_their_geometry_file_and_inline_ones_still_read(tmp_path):
    (tmp_path / "r.geom").write_bytes(geometry_bytes())
    lines = [{"frame": 0, "geometry": "r.geom", "safety_zones": [{"vertices": 0, "faces": 1}],
              "fused_objects": [{"vertices": 2, "faces": 1, "class": "pseudo"}], "known_volumes": [],
              "cell": {"surveilled_space": {"vertices": 0, "faces": 1}, "sensors": [{"name": "c", "frustum": {"vertices": 0, "faces": 1}}]}},
             {"frame": 1, "safety_zones": [{"vertices": 0, "faces": 1}]}]
    (tmp_path / "r.jsonl").write_text("".join(json.dumps(line) + "\n" for line in lines))
    r = cellwatch.read_report(tmp_path / "r.jsonl")
    np.testing.assert_array_equal(r[1]["safety_zones"][0]["vertices"], BOX)
    np.testing.assert_array_equal(r[0]["fused_objects"][0]["faces"], TRIANGLES[:11])
    np.testing.assert_array_equal(r[0]["cell"]["sensors"][0]["frustum"]["vertices"], BOX)
    assert r[0]["safety_zones"][0]["vertices"] is r[1]["safety_zones"][0]["vertices"], "one array per id"
    # Before the geometry file, the arrays were inline: such a report reads as it is.
    old = {"frame": 0, "safety_zones": [{"vertices": BOX.tolist(), "faces": TRIANGLES.tolist()}]}
    (tmp_path / "old.jsonl").write_text(json.dumps(old) + "\n")
    assert cellwatch.read_report(tmp_path / "old.jsonl")[0] == old
    # Ids without a geometry file named.
    (tmp_path / "orphan.jsonl").write_text(json.dumps(lines[1]) + "\n")
    with pytest.raises(cellwatch.GeometryError, match=r"orphan.jsonl:1: safety_zones\[0\]: the mesh refers to a geometry file"):
        cellwatch.read_report(tmp_path / "orphan.jsonl")


@pytest.mark.parametrize("damage, message", [
    (lambda b: b[:-8], r"block 2 at byte 360 runs past the end of the file \(432 bytes\)"),
    (lambda b: b + b"abc", r"truncated block header at byte 440"),
    (lambda b: b"X" + b[1:], r"not a cellwatch geometry file"),
    (lambda b: geometry_bytes(version=2), r"geometry file version 2, this cellwatch reads version 1"),
    (lambda b: b[:16] + struct.pack("<I", 9) + b[20:], r"block 0 at byte 16 has the unknown kind 9"),
])
def test_damaged_files_are_refused_naming_what_is_wrong(tmp_path, damage, message):
    path = tmp_path / "bad.geom"
    path.write_bytes(damage(geometry_bytes()))
    with pytest.raises(cellwatch.GeometryError, match=message):
        cellwatch.GeometryFile(path)
