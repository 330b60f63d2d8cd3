"""Fixtures of the Python tests (docs/python.md "Tests"): the project's own small parts, written
here as binary STL (no third-party model), the small design job the C++ CLI tests use, and the
CLI built from this checkout, when there is one, to compare against."""
import math
import os
import struct
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def extrude_polygon(polygon, z0, z1):
    """A closed prism over a convex counter-clockwise polygon: (vertices, triangles), outward."""
    n = len(polygon)
    v = [(x, y, z0) for x, y in polygon] + [(x, y, z1) for x, y in polygon]
    t = []
    for i in range(n):
        j = (i + 1) % n
        t += [(i, j, n + j), (i, n + j, n + i)]  # the side quad, wound outward
    for i in range(1, n - 1):
        t += [(0, i + 1, i), (n, n + i, n + i + 1)]  # bottom faces -z, top +z
    return np.asarray(v, dtype=float), np.asarray(t, dtype=np.int64)


def ellipse_polygon(a, b, n):
    return [(a * math.cos(2 * math.pi * k / n), b * math.sin(2 * math.pi * k / n)) for k in range(n)]


def rectangle_polygon(w, h):
    return [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]


def write_stl(path, vertices, triangles):
    with open(path, "wb") as f:
        f.write(b"fingerforge python tests".ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for a, b, c in triangles:
            p = vertices[[a, b, c]]
            nrm = np.cross(p[1] - p[0], p[2] - p[0])
            nrm = nrm / np.linalg.norm(nrm)
            f.write(struct.pack("<12fH", *nrm, *p[0], *p[1], *p[2], 0))


# The parts of tests/cli/design_test.cpp: an ellipse, a rectangle and a disc, extruded.
PARTS = {
    "ellipse": (ellipse_polygon(40, 25, 200), 20),
    "rect": (rectangle_polygon(60, 40), 15),
    "disc": (ellipse_polygon(30, 30, 300), 12),
}


def write_parts(folder):
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name, (poly, h) in PARTS.items():
        write_stl(folder / f"{name}.stl", *extrude_polygon(poly, 0, h))
    return folder


JOB_YAML = "finger: {d_f: [5, 11, 17, 25]}\nparts:\n" + "".join(
    f"  - {{name: {n}, file: parts/{n}.stl, mass: 100}}\n" for n in PARTS)


@pytest.fixture(scope="session")
def job_dir(tmp_path_factory):
    """A folder with parts/ and job.yaml: 3 parts × 4 designs × 1,323 poses (a second or two)."""
    d = tmp_path_factory.mktemp("job")
    write_parts(d / "parts")
    (d / "job.yaml").write_text(JOB_YAML)
    return d


def find_cli():
    """This checkout's fingerforge executable: $FINGERFORGE_EXE, else the newest of build/*/fingerforge."""
    exe = os.environ.get("FINGERFORGE_EXE")
    if exe:
        return Path(exe) if Path(exe).is_file() else None
    found = [p for p in (ROOT / "build").glob("*/fingerforge") if p.is_file() and os.access(p, os.X_OK)]
    return max(found, key=lambda p: p.stat().st_mtime) if found else None


@pytest.fixture(scope="session")
def cli():
    exe = find_cli()
    if exe is None:
        pytest.skip("no fingerforge executable in build/*/ (set FINGERFORGE_EXE): the CLI comparison is skipped")
    # The asan preset's test environment (CMakePresets.json), should the executable be that build's:
    # third-party leaks (OCCT) are suppressed so that a report means ours. No effect on other builds.
    os.environ.setdefault("LSAN_OPTIONS", f"suppressions={ROOT / 'tests' / 'lsan.supp'}:print_suppressions=0")
    os.environ.setdefault("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1")
    return exe
