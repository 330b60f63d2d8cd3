#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora, DIR/<target>/ (docs/reliability.md "Fuzzing"): small
hand-made files, valid ones and slightly broken ones, for every path the readers take.
Everything here is made from scratch; no third-party file is copied. The build runs it
(tests/fuzz/CMakeLists.txt) into <build>/tests/fuzz/corpus/; the seeds are not kept in git.

    tests/fuzz/make_corpus.py [--out DIR] [--job-defaults FILE]

--out: the folder to write (default tests/fuzz/corpus/, which git ignores); each target's
       subfolder is written anew.
--job-defaults: the output of `fingerforge design --print-defaults`, added as a job seed.
"""
import argparse
import pathlib
import shutil
import struct

HERE = pathlib.Path(__file__).resolve().parent

# A 2 × 3 × 4 mm box, outward (counter-clockwise seen from outside) triangles.
BOX_V = [(0, 0, 0), (2, 0, 0), (2, 3, 0), (0, 3, 0), (0, 0, 4), (2, 0, 4), (2, 3, 4), (0, 3, 4)]
BOX_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
BOX_T = [t for q in BOX_QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
# A tetrahedron, outward.
TET_V = [(0, 0, 0), (10, 0, 0), (0, 10, 0), (0, 0, 10)]
TET_T = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def inverted(tris):
    return [(a, c, b) for a, b, c in tris]


# --- STL ----------------------------------------------------------------------------------
def stl_ascii(v, tris, name="part", normal="0 0 0", eol="\n"):
    out = [f"solid {name}"]
    for a, b, c in tris:
        out += [f"  facet normal {normal}", "    outer loop"]
        out += [f"      vertex {v[i][0]} {v[i][1]} {v[i][2]}" for i in (a, b, c)]
        out += ["    endloop", "  endfacet"]
    out.append(f"endsolid {name}")
    return (eol.join(out) + eol).encode()


def stl_binary(v, tris, header=b"fingerforge fuzz seed", count=None):
    data = header.ljust(80, b" ")[:80] + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        data += struct.pack("<3f", 0, 0, 0)
        for i in t:
            data += struct.pack("<3f", *v[i])
        data += b"\0\0"
    return data


def stl_seeds():
    s = {}
    s["tet_ascii.stl"] = stl_ascii(TET_V, TET_T)
    s["box_ascii.stl"] = stl_ascii(BOX_V, BOX_T, name="box")
    s["box_ascii_crlf.stl"] = stl_ascii(BOX_V, BOX_T, eol="\r\n")
    s["tet_ascii_nan_normal.stl"] = stl_ascii(TET_V, TET_T, normal="nan nan nan")
    s["tet_ascii_padded.stl"] = stl_ascii(TET_V, TET_T) + b"\0\0\0\x1a"
    s["two_solids.stl"] = stl_ascii(TET_V, TET_T, "a") + stl_ascii([(x + 20, y, z) for x, y, z in TET_V], TET_T, "b")
    s["tet_ascii_no_endsolid.stl"] = stl_ascii(TET_V, TET_T).rsplit(b"endsolid", 1)[0]
    s["tet_ascii_exponents.stl"] = stl_ascii([(0, 0, 0), ("1e1", 0, 0), (0, "+1.0E+01", 0), (0, 0, "10.")], TET_T)
    s["tet_ascii_inverted.stl"] = stl_ascii(TET_V, inverted(TET_T))
    s["tet_ascii_open.stl"] = stl_ascii(TET_V, TET_T[:3])
    s["tet_ascii_truncated.stl"] = stl_ascii(TET_V, TET_T)[:150]
    s["tet_ascii_four_vertices.stl"] = stl_ascii(TET_V, TET_T).replace(
        b"vertex 10 0 0\n", b"vertex 10 0 0\n      vertex 1 1 1\n", 1)
    s["tet_ascii_inf.stl"] = stl_ascii(TET_V, TET_T).replace(b"vertex 10 0 0", b"vertex inf 0 0", 1)
    s["tet_binary.stl"] = stl_binary(TET_V, TET_T)
    s["box_binary.stl"] = stl_binary(BOX_V, BOX_T)
    s["box_binary_solid_header.stl"] = stl_binary(BOX_V, BOX_T, header=b"solid box exported as binary")
    s["tet_binary_degenerate.stl"] = stl_binary(TET_V + [(5, 0, 0)], TET_T + [(0, 1, 4), (0, 0, 1)])
    s["tet_binary_duplicates.stl"] = stl_binary(TET_V, TET_T + [TET_T[0], (0, 1, 2)])
    s["tet_binary_nonmanifold.stl"] = stl_binary(TET_V + [(5, 5, -5)], TET_T + [(0, 1, 4)])
    s["tet_binary_count_too_large.stl"] = stl_binary(TET_V, TET_T, count=5)
    s["tet_binary_count_too_small.stl"] = stl_binary(TET_V, TET_T, count=3)
    s["tet_binary_truncated.stl"] = stl_binary(TET_V, TET_T)[:-7]
    s["tet_binary_far.stl"] = stl_binary([(x + 1e6, y - 3e7, z + 1e5) for x, y, z in TET_V], TET_T)
    s["binary_header_only.stl"] = stl_binary([], [])
    return s


# --- OBJ ----------------------------------------------------------------------------------
def obj(v, faces, extra="", fmt=lambda i: str(i + 1)):
    out = ["# fingerforge fuzz seed", extra] if extra else ["# fingerforge fuzz seed"]
    out += [f"v {x} {y} {z}" for x, y, z in v]
    out += ["f " + " ".join(fmt(i) for i in f) for f in faces]
    return ("\n".join(out) + "\n").encode()


def obj_seeds():
    s = {}
    s["box_quads.obj"] = obj(BOX_V, BOX_QUADS)
    s["tet.obj"] = obj(TET_V, TET_T)
    s["tet_negative_indices.obj"] = obj(TET_V, TET_T, fmt=lambda i: str(i - len(TET_V)))
    s["tet_slashes.obj"] = obj(TET_V, TET_T, extra="vt 0 0\nvn 0 0 1\no tet\ng g1\ns off\nusemtl m\nmtllib m.mtl",
                               fmt=lambda i: f"{i + 1}/1/1")
    s["tet_double_slash.obj"] = obj(TET_V, TET_T, fmt=lambda i: f"{i + 1}//1")
    s["tet_unknown_statements.obj"] = obj(TET_V, TET_T, extra="curv 0 1 1 2\ncstype bspline\nweird stuff")
    s["tet_w_and_colour.obj"] = b"v 0 0 0 1\nv 10 0 0 1 0.5 0.5\nv 0 10 0\nv 0 0 10\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    s["box_crlf_comments.obj"] = obj(BOX_V, BOX_QUADS).replace(b"\n", b" # c\r\n")
    s["tet_open.obj"] = obj(TET_V, TET_T[:3])
    s["tet_inverted.obj"] = obj(TET_V, inverted(TET_T))
    s["index_zero.obj"] = obj(TET_V, [(0, 1, 2)], fmt=lambda i: str(i))
    s["index_out_of_range.obj"] = obj(TET_V, [(0, 1, 9)])
    s["vertex_two_coords.obj"] = b"v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    s["face_two_corners.obj"] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"
    s["no_faces.obj"] = obj(TET_V, [])
    s["nan_vertex.obj"] = b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    s["lone_cr.obj"] = obj(TET_V, TET_T).replace(b"\n", b"\r")
    return s


# --- PLY ----------------------------------------------------------------------------------
def ply_header(fmt, nv, nf, vprops=("float x", "float y", "float z"), fprop="list uchar int vertex_indices",
               extra_elements=""):
    h = ["ply", f"format {fmt} 1.0", "comment fingerforge fuzz seed", f"element vertex {nv}"]
    h += [f"property {p}" for p in vprops]
    if nf is not None:
        h += [f"element face {nf}", f"property {fprop}"]
    if extra_elements:
        h.append(extra_elements)
    h.append("end_header")
    return ("\n".join(h) + "\n").encode()


def ply_ascii(v, faces, **kw):
    body = "".join(" ".join(str(c) for c in p) + "\n" for p in v)
    body += "".join(f"{len(f)} " + " ".join(str(i) for i in f) + "\n" for f in faces)
    return ply_header("ascii", len(v), len(faces), **kw) + body.encode()


def ply_binary(v, faces, big=False, vfmt="fff", count="B", index="i", **kw):
    e = ">" if big else "<"
    body = b"".join(struct.pack(e + vfmt, *p) for p in v)
    body += b"".join(struct.pack(e + count, len(f)) + struct.pack(e + index * len(f), *f) for f in faces)
    return ply_header("binary_big_endian" if big else "binary_little_endian", len(v), len(faces), **kw) + body


def ply_seeds():
    s = {}
    s["tet_ascii.ply"] = ply_ascii(TET_V, TET_T)
    s["box_ascii_quads.ply"] = ply_ascii(BOX_V, BOX_QUADS)
    s["tet_binary_le.ply"] = ply_binary(TET_V, TET_T)
    s["tet_binary_be.ply"] = ply_binary(TET_V, TET_T, big=True)
    s["box_binary_le_double_uint.ply"] = ply_binary(
        BOX_V, BOX_QUADS, vfmt="ddd", index="I", vprops=("double x", "double y", "double z"),
        fprop="list uchar uint vertex_indices")
    s["tet_binary_be_short_ushort.ply"] = ply_binary(
        TET_V, TET_T, big=True, vfmt="hhh", count="H", index="H", vprops=("short x", "short y", "short z"),
        fprop="list ushort ushort vertex_index")
    cloud = [(x, y, z, x / 10, y / 10, z / 10) for x, y, z in [(10, 0, 0), (0, 10, 0), (0, 0, 10), (-10, 0, 0)]]
    nprops = ("float x", "float y", "float z", "float nx", "float ny", "float nz")
    s["cloud_ascii.ply"] = (ply_header("ascii", len(cloud), None, vprops=nprops) +
                            "".join(" ".join(str(c) for c in p) + "\n" for p in cloud).encode())
    s["cloud_binary_le.ply"] = (ply_header("binary_little_endian", len(cloud), None, vprops=nprops) +
                                b"".join(struct.pack("<6f", *p) for p in cloud))
    # Extra vertex properties, a list on the vertex and an extra element after the faces.
    hdr = ply_header("ascii", 4, 4, vprops=("float x", "uchar red", "float y", "list uchar float tex", "float z"),
                     extra_elements="element edge 1\nproperty int vertex1\nproperty int vertex2")
    body = "0 255 0 2 0.5 0.5 0\n10 0 0 0 0\n0 1 10 1 0.25 0\n0 2 0 0 10\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n0 1\n"
    s["tet_ascii_extra_properties.ply"] = hdr + body.encode()
    s["tet_ascii_crlf_header.ply"] = ply_ascii(TET_V, TET_T).replace(b"\n", b"\r\n", 8)
    s["tet_binary_le_truncated.ply"] = ply_binary(TET_V, TET_T)[:-5]
    s["tet_ascii_index_out_of_range.ply"] = ply_ascii(TET_V, TET_T[:3] + [(1, 2, 7)])
    s["count_too_large.ply"] = ply_ascii(TET_V, TET_T).replace(b"element face 4", b"element face 4000000")
    s["no_end_header.ply"] = ply_ascii(TET_V, TET_T).replace(b"end_header", b"end_hdr")
    s["no_format.ply"] = ply_ascii(TET_V, TET_T).replace(b"format ascii 1.0\n", b"")
    s["vertices_only_no_normals.ply"] = ply_header("ascii", 3, None) + b"0 0 0\n1 0 0\n0 1 0\n"
    s["tet_ascii_nan.ply"] = ply_ascii([(0, 0, "nan")] + TET_V[1:], TET_T)
    return s


# --- OFF ----------------------------------------------------------------------------------
def off(v, faces, head="OFF", counts_on_keyword_line=False, vextra="", fextra=""):
    counts = f"{len(v)} {len(faces)} 0"
    out = [f"{head} {counts}"] if counts_on_keyword_line else [head, "# fingerforge fuzz seed", counts]
    out += [f"{x} {y} {z}{vextra}" for x, y, z in v]
    out += [f"{len(f)} " + " ".join(str(i) for i in f) + fextra for f in faces]
    return ("\n".join(out) + "\n").encode()


def off_seeds():
    s = {}
    s["tet.off"] = off(TET_V, TET_T)
    s["box_quads.off"] = off(BOX_V, BOX_QUADS)
    s["box_counts_on_keyword_line.off"] = off(BOX_V, BOX_QUADS, counts_on_keyword_line=True)
    s["tet_coff.off"] = off(TET_V, TET_T, head="COFF", vextra=" 255 0 0 255", fextra=" 1 0 0")
    s["tet_noff.off"] = off(TET_V, TET_T, head="NOFF", vextra=" 0 0 1")
    s["tet_stcnoff.off"] = off(TET_V, TET_T, head="STCNOFF", vextra=" 0 0 1 1 1 1 1 0.5 0.5")
    s["tet_comments_crlf.off"] = off(TET_V, TET_T).replace(b"\n", b" # note\r\n")
    s["tet_inverted.off"] = off(TET_V, inverted(TET_T))
    s["tet_open.off"] = off(TET_V, TET_T[:2])
    s["tet_index_out_of_range.off"] = off(TET_V, TET_T[:3] + [(1, 2, 4)])
    s["tet_counts_too_large.off"] = off(TET_V, TET_T).replace(b"4 4 0", b"4000 4 0")
    s["tet_truncated.off"] = off(TET_V, TET_T)[:-12]
    s["binary.off"] = b"OFF BINARY\n"
    s["four_d.off"] = b"4OFF\n1 0 0\n0 0 0 0\n"
    s["zero_faces.off"] = off(TET_V, [])
    return s


# --- job ----------------------------------------------------------------------------------
JOB_MIN = """parts:
  - {name: box, file: parts/box.stl, mass: 120}
"""
JOB_FULL = """# every section, explicit values
method: paper
grasp_space:
  depth: 4.5
  theta: {from: 0, to: 3.1, step: 0.2}
  y_o: {from: -5, to: 5, step: 2.5}
finger:
  d_f: [7, 11, 33]
  d_f_max: 40
  tip_depth: 2
  contact_tolerance: 0.05
  point_cloud_radius: 0.4
  tip_radius: 1.5
  mount: flat
  flat: {plate_thickness: 5, bolts_lateral: 3, bolts_depth: 2, bolt_pitch_lateral: 12}
gripper:
  force: 40
  opening: {min: 0, max: 80}
quality:
  weights: {fc: 0.4, com: 0.2, r: 0.2, v: 0.2}
  robustness: {samples: 5, sigma_theta: 0.01, sigma_y: 0.2, alpha: 0.5}
  seed: 42
  gravity: 9.80665
baseline: {cone_edges: 16, torque_scale: 12}
tessellation: {chordal_deflection: 0.02, angular_deflection: 0.05}
parts:
  - name: housing
    file: parts/housing.step
    units: cm
    up: -y
    rotate_deg: [0, 90, +45]
    mass: 300
    friction: 0.5
    com: [1, 2.5, -3e-1]
  - name: cloud
    file: /abs/scan.ply
    mass: 12.5
    com: [0, 0, 0]
"""
JOB_ANCHORS = """defaults: &part {mass: 100, friction: 0.6}
parts:
  - {<<: *part, name: a, file: a.stl}
"""
JOB_ALIAS_OK = """finger:
  d_f: &spacings [5, 9]
parts:
  - name: a
    file: a.stl
    mass: 10
    rotate_deg: [0, 0, 0]
  - name: b
    file: "b with spaces.obj"
    mass: !!float 20
    units: in
    up: x
"""
JOB_BROKEN = {
    "unknown_key.yaml": JOB_MIN.replace("mass: 120", "mass: 120, frictoin: 0.4"),
    "wrong_type.yaml": JOB_MIN.replace("120", "heavy"),
    "weights_sum.yaml": "quality: {weights: {fc: 0.3, com: 0.3, r: 0.3, v: 0.3}}\n" + JOB_MIN,
    "range_from_gt_to.yaml": "grasp_space: {y_o: {from: 3, to: -3, step: 1}}\n" + JOB_MIN,
    "zero_step.yaml": "grasp_space: {theta: {from: 0, to: 1, step: 0}}\n" + JOB_MIN,
    "d_f_range.yaml": "finger: {d_f: {from: 5, to: 9, step: 2}}\n" + JOB_MIN,
    "duplicate_names.yaml": JOB_MIN + "  - {name: box, file: b.stl, mass: 1}\n",
    "no_parts.yaml": "grasp_space: {depth: 5}\n",
    "empty_parts.yaml": "parts: []\n",
    "not_yaml.yaml": "parts: [ {name: a, file: b\n",
    "scalar_root.yaml": "42\n",
    "empty.yaml": "",
    "tabs.yaml": "parts:\n\t- name: a\n",
    "bad_unit.yaml": JOB_MIN.replace("mass: 120", "mass: 120, units: km"),
    "seed_negative.yaml": "quality: {seed: -1}\n" + JOB_MIN,
    "samples_big.yaml": "quality: {robustness: {samples: 1000000}}\n" + JOB_MIN,
    "cone_edges_small.yaml": "baseline: {cone_edges: 2}\n" + JOB_MIN,
    "nan.yaml": "grasp_space: {depth: .nan}\n" + JOB_MIN,
    "mount.yaml": "finger: {mount: clamp}\n" + JOB_MIN,
    "key_not_scalar.yaml": "? [a, b]\n: 1\n" + JOB_MIN,
    "multi_document.yaml": JOB_MIN + "---\n" + JOB_MIN,
    "method_unknown.yaml": "method: exact\n" + JOB_MIN,
    "grip_force_zero.yaml": "gripper: {force: 0}\n" + JOB_MIN,
    "d_f_too_wide.yaml": "finger: {d_f: [20, 60]}\n" + JOB_MIN,
    "optimiser_unknown.yaml": "optimiser: {method: simplex, max_evaluations: 0}\n" + JOB_MIN,
    "optimiser_nlopt.yaml": "optimiser: {method: nlopt, algorithm: crs2, on_steps: false, seed: 3}\n" + JOB_MIN,
}


def job_seeds(defaults):
    s = {"minimal.yaml": JOB_MIN, "full.yaml": JOB_FULL, "anchors_merge.yaml": JOB_ANCHORS,
         "alias_tags.yaml": JOB_ALIAS_OK}
    s.update(JOB_BROKEN)
    if defaults is not None:
        s["print_defaults.yaml"] = defaults
    return {k: v.encode() for k, v in s.items()}


# --- quality ------------------------------------------------------------------------------
OK_CONTACTS = '[{"p": [-3, 5, 0], "n": [0, -1, 0]}, {"p": [3, 5, 0], "n": [0, -1, 0]}, {"p": [0, -5, 0], "n": [0, 1, 0]}]'
QUALITY = {
    "object1.json": '{"mu": 0.6, "contacts": ' + OK_CONTACTS + '}',
    "object2_all_keys.json": """{"mu": 0.6, "contacts": [
  {"p": [8.660254037844386, 5, 0], "n": [-1.7320508075688772, -1, 0]},
  {"p": [-8.660254037844386, 5, 0], "n": [1.7320508075688772, -1, 0]},
  {"p": [0, -10, 0], "n": [0, 2, 0]}],
  "bbox": [20, 20], "d_f_max": 33, "cone_edges": 8, "torque_scale": 10}""",
    "torque_scale_only.json": '{"mu": 0.3, "torque_scale": 5, "cone_edges": 4, "contacts": ' + OK_CONTACTS + '}',
    "collinear_rank5.json": '{"mu": 0.6, "bbox": [10, 10], "contacts": [{"p": [0, 0, 0], "n": [1, 0, 0]}, '
                            '{"p": [1, 0, 0], "n": [-1, 0, 0]}, {"p": [2, 0, 0], "n": [1, 0, 0]}]}',
    "same_point.json": '{"mu": 1e-3, "bbox": [1e-3, 1e9], "d_f_max": 1e-6, "contacts": [{"p": [0, 0, 0], "n": [0, 0, 1]}, '
                       '{"p": [0, 0, 0], "n": [0, 0, 1]}, {"p": [0, 0, 0], "n": [0, 0, -1e-300]}]}',
    "zero_normal.json": '{"mu": 0.6, "contacts": [{"p": [0, 0, 0], "n": [0, 0, 0]}, '
                        '{"p": [1, 0, 0], "n": [-1, 0, 0]}, {"p": [2, 0, 0], "n": [1, 0, 0]}]}',
    "unknown_key.json": '{"mu": 0.6, "contact": [], "contacts": ' + OK_CONTACTS + '}',
    "mu_string.json": '{"mu": "high", "contacts": ' + OK_CONTACTS + '}',
    "two_contacts.json": '{"mu": 0.6, "contacts": [{"p": [-3, 5, 0], "n": [0, -1, 0]}]}',
    "cone_edges_fraction.json": '{"mu": 0.6, "cone_edges": 2.5, "contacts": ' + OK_CONTACTS + '}',
    "bbox_negative.json": '{"mu": 0.6, "bbox": [20, -1], "contacts": ' + OK_CONTACTS + '}',
    "array_root.json": '[1, 2, 3]',
    "invalid.json": '{"mu": 0.6, "contacts": [',
    "empty.json": '',
    "huge_numbers.json": '{"mu": 1e308, "torque_scale": 1e-308, "contacts": [{"p": [1e300, 0, 0], "n": [1, 0, 0]}, '
                         '{"p": [-1e300, 0, 0], "n": [-1, 1e-300, 0]}, {"p": [0, 1e300, 0], "n": [0, 1, 0]}]}',
    "unicode_key.json": '{"mu": 0.6, "\\u00b5": 1, "contacts": ' + OK_CONTACTS + '}',
    # The hold check's input (SPEC §11.3): a whole one, one with torsion and points, and bad ones.
    "hold_all_keys.json": '{"mu": 0.6, "contacts": ' + OK_CONTACTS + ', "hold": {"mass": 100, "gravity": 9.81, '
                          '"load": 5, "load_point": [0, 20, 0], "fingers": [2, 2, 1], "x_g": [0, -1, 0], '
                          '"grip_force": 70, "torsion": 0}}',
    "hold_torsion_points.json": '{"mu": 0.6, "contacts": ' + OK_CONTACTS + ', "hold": {"mass": 50, "torsion": 0.6, '
                                '"points": [[0, 0, 0], [30, 0, 0], [0, 30, 5]]}}',
    "hold_one_finger.json": '{"mu": 0.6, "contacts": ' + OK_CONTACTS + ', "hold": {"mass": 10, "fingers": [1, 1, 1]}}',
    "hold_no_mass.json": '{"mu": 0.6, "contacts": ' + OK_CONTACTS + ', "hold": {"load": 5}}',
    # Four contacts (a 2 + 2 finger, issue 17 §1): a whole one, and its hold with the default fingers.
    "four_circle.json": '{"mu": 0.6, "bbox": [20, 20], "d_f_max": 20, "cone_edges": 6, "contacts": ['
                        '{"p": [10, 0, 0], "n": [-1, 0, 0]}, {"p": [0, 10, 0], "n": [0, -1, 0]}, '
                        '{"p": [-10, 0, 0], "n": [1, 0, 0]}, {"p": [0, -10, 0], "n": [0, 1, 0]}]}',
    "four_hold.json": '{"mu": 0.5, "contacts": [{"p": [-20, 5, 0], "n": [1, 0, 0]}, {"p": [-20, -5, 0], "n": [1, 0, 0]}, '
                      '{"p": [20, 5, 0], "n": [-1, 0, 0]}, {"p": [20, -5, 0], "n": [-1, 0, 0]}], '
                      '"hold": {"mass": 200, "load": 1, "load_point": [0, 30, 0], "fingers": [1, 1, 2, 2]}}',
}


def write(out, target, files):
    d = out / target
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    for name, data in sorted(files.items()):
        (d / name).write_bytes(data)
    print(f"{d}: {len(files)} files, {sum(len(v) for v in files.values())} bytes")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=pathlib.Path, default=HERE / "corpus")
    ap.add_argument("--job-defaults", type=pathlib.Path)
    args = ap.parse_args()
    defaults = args.job_defaults.read_text() if args.job_defaults else None
    seeds = {"stl": stl_seeds(), "obj": obj_seeds(), "ply": ply_seeds(), "off": off_seeds(),
             "job": job_seeds(defaults), "quality": {k: v.encode() for k, v in QUALITY.items()}}
    for target, files in seeds.items():
        write(args.out, target, files)


if __name__ == "__main__":
    main()
