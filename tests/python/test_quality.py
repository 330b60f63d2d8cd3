"""fingerforge.quality: the paper's Table 1 (SPEC §9; the values tests/grasp/measures_test.cpp
asserts), many grasps at once equal to one at a time on any thread count, the CLI's answer, and
the errors."""
import json
import math
import subprocess

import numpy as np
import pytest

import fingerforge as ff

MU = 0.6  # SPEC §9
S3 = math.sqrt(3.0)
# Table 1, object 1 with SPEC §9's correction of the first point; object 2: 120° on a circle.
OBJECT1 = (np.array([[-3, 5, 0], [3, 5, 0], [0, -5, 0]], float), np.array([[0, -1, 0], [0, -1, 0], [0, 1, 0]], float))
OBJECT2 = (np.array([[5 * S3, 5, 0], [-5 * S3, 5, 0], [0, -10, 0]]),
           np.array([[-S3 / 2, -0.5, 0], [S3 / 2, -0.5, 0], [0, 1, 0]]))


@pytest.mark.parametrize("lp", ["in-house", "clp"])
def test_table1_object1(lp):
    q = ff.quality(*OBJECT1, MU, lp=lp)
    assert q.lp_status == "optimal" and q.rank == 6 and q.force_closure
    assert q.q_fc == pytest.approx(0.75, abs=1e-12)
    assert q.d == pytest.approx(0.75 * MU / math.sqrt(2), abs=1e-12)
    assert q.q_com == pytest.approx(2 / 3, abs=1e-12)
    assert math.isnan(q.q_v) and math.isnan(q.epsilon)


@pytest.mark.parametrize("lp", ["in-house", "clp"])
def test_table1_object2(lp):
    q = ff.quality(*OBJECT2, MU, lp=lp)
    assert q.rank == 6 and q.force_closure
    assert q.q_fc == pytest.approx(1.0, abs=1e-12)
    assert q.q_com == pytest.approx(1.0, abs=1e-12)


def test_printed_object1_is_rank_five():
    p, n = OBJECT1[0].copy(), OBJECT1[1]
    p[0] = [3, 5, 0]  # as the paper prints it: two contacts coincide
    q = ff.quality(p, n, MU)
    assert q.rank == 5 and not q.force_closure


def random_grasps(count, contacts=3, seed=1):
    rng = np.random.default_rng(seed)
    p = rng.uniform(-20, 20, (count, contacts, 3))
    n = -p * np.array([1, 1, 0]) + 0.3 * rng.normal(size=p.shape)
    return p, n


def test_vectorised_equals_one_at_a_time_and_threads_do_not_matter():
    p, n = random_grasps(300)
    p[:2], n[:2] = [OBJECT1[0], OBJECT2[0]], [OBJECT1[1], OBJECT2[1]]
    kw = dict(bbox=[60, 40], d_f_max=80)
    many = ff.quality(p, n, MU, threads=2, **kw)
    assert many.q_fc.shape == (300,) and many.rank.dtype == np.int32
    assert many.q_fc[0] == pytest.approx(0.75, abs=1e-12) and many.q_fc[1] == pytest.approx(1.0, abs=1e-12)
    for i in range(0, 300, 37):
        one = ff.quality(p[i], n[i], MU, **kw)
        for k in ("rank", "force_closure", "q_fc", "q_com", "q_v", "v", "v_std", "d"):
            a, b = getattr(one, k), getattr(many, k)[i]
            assert (a == b) or (math.isnan(a) and math.isnan(b)), (i, k)
    single = ff.quality(p, n, MU, threads=1, **kw)
    for k in ("rank", "force_closure", "q_fc", "q_com", "q_v", "v", "d"):
        np.testing.assert_array_equal(getattr(single, k), getattr(many, k))
    np.testing.assert_array_equal(single.lp_status, many.lp_status)


def test_a_hundred_thousand_grasps_and_four_contacts():
    p, n = random_grasps(100_000, seed=2)
    q = ff.quality(p, n, MU)
    assert q.q_fc.shape == (100_000,) and np.isfinite(q.q_com).all()
    assert 0 < q.force_closure.sum() < 100_000
    p4, n4 = random_grasps(50, contacts=4, seed=3)
    q4 = ff.quality(p4, n4, MU, epsilon=True, torque_scale=20)
    assert q4.rank.shape == (50,) and np.isfinite(q4.epsilon).all()
    df = q4.to_pandas()
    assert len(df) == 50 and "q_fc" in df


def test_matches_the_cli(cli, tmp_path):
    p, n = random_grasps(5, seed=4)
    for i in range(5):
        inp = {"mu": MU, "bbox": [60, 40], "d_f_max": 80,
               "contacts": [{"p": p[i, c].tolist(), "n": n[i, c].tolist()} for c in range(3)]}
        (tmp_path / "in.json").write_text(json.dumps(inp))
        out = json.loads(subprocess.run([str(cli), "quality", str(tmp_path / "in.json")], check=True,
                                        capture_output=True, text=True).stdout)
        q = ff.quality(p[i], n[i], MU, bbox=[60, 40], d_f_max=80, epsilon=True)
        assert q.rank == out["rank"] and q.force_closure == out["force_closure"] and q.lp_status == out["lp_status"]
        for k in ("q_com", "q_v", "v", "v_std", "epsilon") + (("q_fc", "d") if out["q_fc"] is not None else ()):
            assert getattr(q, k) == pytest.approx(out[k], rel=1e-13, abs=1e-15), k


def test_errors_name_the_field():
    with pytest.raises(ff.InputError, match=r"^mu:"):
        ff.quality(*OBJECT1, 0.0)
    with pytest.raises(ff.InputError, match=r"^points: expected an array of shape \(N, 3, 3\)"):
        ff.quality(np.zeros((4, 2, 3)), np.zeros((4, 2, 3)), MU)
    with pytest.raises(ff.InputError, match=r"^normals:"):
        ff.quality(np.zeros((4, 3, 3)), np.zeros((5, 3, 3)), MU)
    with pytest.raises(ff.InputError, match=r"^lp:"):
        ff.quality(*OBJECT1, MU, lp="simplex")
    p, n = random_grasps(20)
    p[7, 1, 0] = np.nan
    n[12, 2] = 0
    with pytest.raises(ff.InputError, match=r"^grasp 7: ") as e:
        ff.quality(p, n, MU)
    assert isinstance(e.value, ValueError)


def box_grasp(a=30.0, d=20.0):
    # Finger 1 at (−a, 0, 0) pushing +x, finger 2's two tips at (a, ±d/2, 0) pushing −x.
    p = np.array([[-a, 0, 0], [a, d / 2, 0], [a, -d / 2, 0]])
    n = np.array([[1, 0, 0], [-1, 0, 0], [-1, 0, 0]], float)
    return p, n


def test_hold_of_a_box_grasp_is_half_its_weight_over_mu():
    p, n = box_grasp()
    q = ff.quality(p, n, MU, hold={"mass": 100, "load": 0})
    assert q.hold_status == "optimal"
    assert q.f_req == pytest.approx(0.1 * 9.81 / (2 * MU), rel=1e-9)
    assert q.q_hold == pytest.approx(1 - q.f_req / 70, rel=1e-12)
    one_finger = ff.quality(p, n, MU, hold={"mass": 100, "fingers": [2, 2, 2], "x_g": [1, 0, 0]})
    assert one_finger.hold_status == "infeasible" and one_finger.f_req == math.inf and one_finger.q_hold == 0
    assert ff.quality(p, n, MU).f_req is None and "f_req" not in ff.quality(p, n, MU).to_dict()


def test_hold_matches_the_cli_with_points_and_per_grasp_values(cli, tmp_path):
    rng = np.random.default_rng(5)
    p, n = random_grasps(6, seed=6)
    cloud = rng.uniform(-30, 30, (200, 3))
    hold = {"mass": 250, "load": 3, "grip_force": 40, "torsion": 0.5, "points": cloud}
    many = ff.quality(p, n, MU, hold=hold)
    x_g = np.tile([1.0, 0.2, 0.0], (6, 1))
    per_grasp = ff.quality(p, n, MU, hold=dict(hold, x_g=x_g, load_point=cloud[:6]))
    for i in range(6):
        for q, extra in ((many, {"points": cloud.tolist()}),
                         (per_grasp, {"x_g": x_g[i].tolist(), "load_point": cloud[i].tolist()})):
            inp = {"mu": MU, "contacts": [{"p": p[i, c].tolist(), "n": n[i, c].tolist()} for c in range(3)],
                   "hold": {"mass": 250, "load": 3, "grip_force": 40, "torsion": 0.5, **extra}}
            (tmp_path / "in.json").write_text(json.dumps(inp))
            out = json.loads(subprocess.run([str(cli), "quality", str(tmp_path / "in.json")], check=True,
                                            capture_output=True, text=True).stdout)["hold"]
            assert q.hold_status[i] == out["status"]
            assert q.q_hold[i] == pytest.approx(out["q_hold"], rel=1e-12, abs=1e-15)
            if out["f_req"] is not None:
                assert q.f_req[i] == pytest.approx(out["f_req"], rel=1e-12)


def test_tip_stiffness_adds_the_closes_split_as_the_cli_gives_it(cli, tmp_path):
    # A box: finger 2's far tip 0.05 mm behind its twin; each of finger 2's tips lifts
    # Z = W/4.0025, finger 1's 2.0025 Z, so F = 2.0025 Z/µ free and 2Z/µ + kδ with the close's
    # split (tests/grasp/quality_cli_test.cpp).
    z = 0.2 * 9.81 / 4.0025
    p = np.array([[-20, 0, 0], [20.05, 12.5, 0], [20, -12.5, 0]], dtype=float)
    n = np.array([[1, 0, 0], [-1, 0, 0], [-1, 0, 0]], dtype=float)
    q = ff.quality(p, n, 0.5, hold={"mass": 200, "load": 0, "tip_stiffness": 10})
    assert q.f_req == pytest.approx(2.0025 * z / 0.5, rel=1e-9)
    assert q.f_req_close == pytest.approx(2 * z / 0.5 + 0.5, rel=1e-9)
    assert "f_req_close" not in ff.quality(p, n, 0.5, hold={"mass": 200}).to_dict()
    ps, ns = random_grasps(6, seed=9)
    many = ff.quality(ps, ns, MU, hold={"mass": 250, "load": 3, "tip_stiffness": 300}, threads=2)
    assert many.f_req_close.shape == (6,)
    for i in range(6):
        inp = {"mu": MU, "contacts": [{"p": ps[i, c].tolist(), "n": ns[i, c].tolist()} for c in range(3)],
               "hold": {"mass": 250, "load": 3, "tip_stiffness": 300}}
        (tmp_path / "in.json").write_text(json.dumps(inp))
        out = json.loads(subprocess.run([str(cli), "quality", str(tmp_path / "in.json")], check=True,
                                        capture_output=True, text=True).stdout)["hold"]
        if out["close"]["f_req"] is None:
            assert not np.isfinite(many.f_req_close[i])
        else:
            assert many.f_req_close[i] == pytest.approx(out["close"]["f_req"], rel=1e-9)
            assert many.f_req_close[i] >= many.f_req[i] * (1 - 1e-7)


def test_hold_errors_are_the_clis():
    p, n = box_grasp()
    with pytest.raises(ff.InputError, match=r"hold\.mass: missing"):
        ff.quality(p, n, MU, hold={"load": 1})
    with pytest.raises(ff.InputError, match=r"hold\.fingers"):
        ff.quality(p, n, MU, hold={"mass": 1, "fingers": [1, 3, 2]})
    with pytest.raises(ff.InputError, match=r"hold\.x_g: expected \[x, y, z\] or an array of shape \(N, 3\)"):
        ff.quality(np.stack([p, p]), np.stack([n, n]), MU, hold={"mass": 1, "x_g": np.ones((3, 3))})
    with pytest.raises(ff.InputError, match=r"unknown key"):
        ff.quality(p, n, MU, hold={"mass": 1, "masss": 2})
