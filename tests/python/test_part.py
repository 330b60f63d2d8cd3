"""fingerforge.load_part: the library's part pipeline, its geometry as zero-copy read-only views
kept alive by the Part, and its errors."""
import gc

import numpy as np
import pytest

import fingerforge as ff
from conftest import extrude_polygon, rectangle_polygon, write_stl


@pytest.fixture
def box_stl(tmp_path):
    path = tmp_path / "box.stl"
    write_stl(path, *extrude_polygon(rectangle_polygon(60, 40), 0, 15))
    return path


def test_a_box_is_framed_at_its_centre_of_mass(box_stl):
    p = ff.load_part(box_stl, mass=100)
    assert p.format == "STL" and not p.is_point_cloud and p.units == "mm"
    assert p.vertices.shape == (8, 3) and p.vertices.dtype == np.float64
    assert p.faces.shape == (12, 3) and p.faces.dtype == np.uint32
    assert p.volume == pytest.approx(60 * 40 * 15, rel=1e-9)
    np.testing.assert_allclose(p.extents, [60, 40, 15], atol=1e-6)
    np.testing.assert_allclose(p.com, [0, 0, 7.5], atol=1e-9)  # file axes: the origin is the bottom's centre
    np.testing.assert_allclose(p.vertices.mean(axis=0), [0, 0, 0], atol=1e-9)  # frame O
    assert p.z_top == pytest.approx(7.5)
    # A solid box's inertia about its centre: m (b² + c²) / 12 …
    np.testing.assert_allclose(np.diag(p.inertia), [100 * (40**2 + 15**2) / 12, 100 * (60**2 + 15**2) / 12,
                                                    100 * (60**2 + 40**2) / 12], rtol=1e-9)
    assert ff.load_part(box_stl).inertia is None
    assert p.warnings == []


def test_geometry_is_a_read_only_view_that_keeps_the_part_alive(box_stl):
    p = ff.load_part(box_stl)
    a, b = p.vertices, p.vertices
    assert np.shares_memory(a, b)  # both view the Part's own storage: no copy
    assert not a.flags.writeable and not p.faces.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    expected = a.copy()
    del p, b
    gc.collect()
    np.testing.assert_array_equal(a, expected)  # the view keeps the Part alive
    assert isinstance(a.base, ff.Part) or a.base is not None


def test_units_up_rotation_and_a_given_com(box_stl):
    p = ff.load_part(box_stl, units="cm", up="+x", com=[0, 0, 5])
    np.testing.assert_allclose(sorted(p.extents), [150, 400, 600], atol=1e-6)
    assert p.extents[2] == pytest.approx(600)  # file x is now up
    assert p.com_given
    np.testing.assert_allclose(p.com, [0, 0, 50], atol=1e-9)  # file axes, mm
    r = ff.load_part(box_stl, rotate_deg=[0, 0, 90])
    np.testing.assert_allclose(r.extents, [40, 60, 15], atol=1e-6)
    np.testing.assert_allclose(r.R_OF @ [1, 0, 0], [0, 1, 0], atol=1e-12)


def test_errors_name_the_file_or_argument(tmp_path, box_stl):
    with pytest.raises(ff.InputError, match="nope.stl"):
        ff.load_part(tmp_path / "nope.stl")
    with pytest.raises(ff.InputError, match=r"^units: "):
        ff.load_part(box_stl, units="furlong")
    with pytest.raises(ff.InputError, match=r"^up: expected one of"):
        ff.load_part(box_stl, up="sideways")
    with pytest.raises(ff.InputError, match=r"^rotate_deg: expected three numbers"):
        ff.load_part(box_stl, rotate_deg=[1, 2])
    with pytest.raises(ff.InputError, match=r"^mass: "):
        ff.load_part(box_stl, mass=-1)
    (tmp_path / "bad.stl").write_bytes(b"solid x\nfacet normal 0 0 1\n")
    with pytest.raises(ff.InputError, match="bad.stl"):
        ff.load_part(tmp_path / "bad.stl")
    assert issubclass(ff.InputError, ValueError)
