"""fingerforge.design: the demo-sized job of tests/cli through the library gives the CLI's
result.json and tables byte for byte, the per-pose arrays hold the tables' values, and the same
job gives the same arrays on any thread count."""
import csv
import json
import subprocess

import numpy as np
import pytest

import fingerforge as ff

TABLES = ["feasible_counts.csv", "best_worst.csv", "fingertip_scores.csv", "chosen_grasps.csv",
          "epsilon_comparison.csv"]


def num(v):
    # The tables' number format (src/design/outputs.cpp): 10 significant digits, "0" for zero.
    return "0" if v == 0 else "%.10g" % v


def results_of(out):
    """result.json without its provenance, and the tables (tests/support's run_results)."""
    j = json.loads((out / "result.json").read_text())
    j.pop("provenance")
    return j, {t: (out / t).read_bytes() for t in TABLES}


@pytest.fixture(scope="module")
def run(job_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("py-out")
    return ff.design(job_dir / "job.yaml", out=out)


def test_the_cli_and_the_library_give_the_same_run(run, job_dir, cli, tmp_path):
    subprocess.run([str(cli), "design", str(job_dir / "job.yaml"), "--out", str(tmp_path), "--no-report",
                    "--no-fingers", "--quiet"], check=True, capture_output=True)
    cli_json, cli_tables = results_of(tmp_path)
    py_json, py_tables = results_of(run.out)
    assert py_json == cli_json
    assert py_tables == cli_tables
    assert run.chosen["d_f"] == cli_json["chosen"]["d_f"]
    assert run.chosen["fs"] == cli_json["chosen"]["fs"]


@pytest.mark.skipif(not ff.HAVE_CAD, reason="the demo parts are OpenCASCADE solids")
def test_the_demo_job_gives_the_demos_choice(cli, tmp_path):
    # `fingerforge demo` writes its five parts and demo.yaml, and runs them (a few seconds).
    r = subprocess.run([str(cli), "demo", "--out", str(tmp_path / "demo")], check=True, capture_output=True,
                       encoding="utf-8")
    py = ff.design(tmp_path / "demo" / "demo.yaml", tmp_path / "py")
    assert results_of(tmp_path / "py") == results_of(tmp_path / "demo")
    assert f"d_f = {py.chosen['d_f']:g} mm" in r.stdout and f"FS = {py.chosen['fs']:.4f}" in r.stdout
    assert len(py.parts) == 5


def test_method_paper_gives_the_clis_run_too(job_dir, cli, tmp_path):
    job = job_dir / "paper.yaml"
    job.write_text("method: paper\n" + (job_dir / "job.yaml").read_text())
    py = ff.design(job, tmp_path / "py")
    subprocess.run([str(cli), "design", str(job), "--out", str(tmp_path / "cli"), "--no-report", "--no-fingers",
                    "--quiet"], check=True, capture_output=True)
    assert results_of(tmp_path / "py") == results_of(tmp_path / "cli")
    assert py.json["settings"]["method"] == "paper"


def test_the_result(run):
    assert run.parts == ["ellipse", "rect", "disc"]
    assert run.computed_rows == 3 * 4 * 63 * 21 and run.reused_rows == 0
    assert run.chosen is not None and run.chosen_index is not None
    assert run.chosen["d_f"] in (5, 11, 17, 25)
    assert run.chosen["fs"] == np.nanmax(run.fs)
    assert run.json["chosen"]["d_f"] == run.chosen["d_f"]
    best = run.best_grasps
    assert list(best) == run.parts and all(g["q_net"] > 0 for g in best.values())
    assert run.db == run.out / "fingerforge.db" and run.db.exists()
    assert "d_f" in run.summary()
    t = run.poses
    assert len(t["q_net"]) == 3 * 4 * 63 * 21
    feasible = t["check"] == 0
    assert np.isnan(t["q_net"][~feasible]).all() and np.isfinite(t["q_net"][feasible]).all()
    f = run.feasible_poses()
    np.testing.assert_array_equal(f["q_net"], t["q_net"][feasible])
    df = run.poses_frame()
    assert len(df) == len(t["q_net"]) and set(df["part_name"].unique()) == set(run.parts)
    assert (df["check_name"] == "feasible").sum() == feasible.sum()


def test_the_per_pose_arrays_hold_the_tables_values(run):
    t, d = run.poses, run.designs
    nd, npose = len(d["d_f"]), len(run.theta) * len(run.y_o)
    design_of = {num(x): i for i, x in enumerate(d["d_f"])}
    part_of = {n: i for i, n in enumerate(run.parts)}

    def row(pi, di, pose):
        i = (pi * nd + di) * npose + pose
        assert t["part"][i] == pi and t["design"][i] == di and t["pose"][i] == pose
        return i

    with open(run.out / "best_worst.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows
    for r in rows:
        di, pi = design_of[r["d_f"]], part_of[r["part"]]
        i = row(pi, di, d["best_pose" if r["grasp"] == "best" else "worst_pose"][di, pi])
        for k in ("theta", "y_o", "q_fc", "q_com", "q_r", "q_v", "q_net", "f_req", "q_hold"):
            assert num(t[k][i]) == r[k], (r["d_f"], r["part"], r["grasp"], k)
    with open(run.out / "feasible_counts.csv") as f:
        for r in csv.DictReader(f):
            di, pi = design_of[r["d_f"]], part_of[r["part"]]
            checks = t["check"][(pi * nd + di) * npose:(pi * nd + di + 1) * npose]
            assert int(r["feasible"]) == (checks == 0).sum() == d["feasible_count"][di, pi]
            for c, name in enumerate(ff.CHECK_NAMES):
                if name in r:
                    assert int(r[name]) == (checks == c).sum(), name
    with open(run.out / "fingertip_scores.csv") as f:
        for r in csv.DictReader(f):
            di = design_of[r["d_f"]]
            assert r["feasible_for_set"] == ("yes" if d["feasible_for_set"][di] else "no")
            assert r["fs"] == (num(d["fs"][di]) if d["feasible_for_set"][di] else "")


def test_same_arrays_on_one_and_two_threads_and_without_outputs(run, job_dir, tmp_path):
    one = ff.design(job_dir / "job.yaml", threads=1)
    assert one.out is None and one.db is None  # nothing written: a temporary store
    two = ff.design(ff.Job(job_dir / "job.yaml"), db=tmp_path / "two.db", threads=2)
    assert two.db.exists()
    for k, v in run.poses.items():
        np.testing.assert_array_equal(one.poses[k], v, err_msg=k)
        np.testing.assert_array_equal(two.poses[k], v, err_msg=k)
    assert one.json["designs"] == run.json["designs"] == two.json["designs"]


def test_a_rerun_on_the_store_reuses_every_row(run, job_dir, tmp_path):
    again = ff.design(job_dir / "job.yaml", tmp_path, db=run.db)
    assert again.computed_rows == 0 and again.reused_rows == run.computed_rows
    assert again.json["designs"] == run.json["designs"]


def test_report_from_the_store(run, tmp_path):
    r = ff.report(run.db, tmp_path / "report")
    assert r["run_id"] >= run.run_id and (tmp_path / "report" / "report.html").exists()


@pytest.mark.skipif(not ff.HAVE_CAD, reason="built without OpenCASCADE")
def test_fingers_and_report_as_the_cli_writes_them(job_dir, cli, tmp_path):
    py = ff.design(job_dir / "job.yaml", tmp_path / "py", fingers=True, report=True)
    subprocess.run([str(cli), "design", str(job_dir / "job.yaml"), "--out", str(tmp_path / "cli"), "--quiet"],
                   check=True, capture_output=True)
    for name in ("finger1.step", "finger2.stl", "finger1.3mf", "fingers.json"):
        assert (tmp_path / "py" / "fingers" / name).read_bytes() == (tmp_path / "cli" / "fingers" / name).read_bytes()
    assert (tmp_path / "py" / "report.html").exists() and "report_s" in py.times
    with pytest.raises(ff.InputError, match="^out:"):
        ff.design(job_dir / "job.yaml", report=True)


@pytest.mark.skipif(not ff.HAVE_SIM, reason="built without the sim module")
def test_verify_gives_the_clis_verified_choice(job_dir, cli, tmp_path):
    py = ff.design(job_dir / "job.yaml", tmp_path / "py", verify={"grasps": 2, "max_designs": 2, "cycles": 0})
    subprocess.run([str(cli), "design", str(job_dir / "job.yaml"), "--out", str(tmp_path / "cli"), "--no-report",
                    "--no-fingers", "--quiet", "--verify=2", "--verify-designs", "2", "--verify-cycles", "0"],
                   check=True, capture_output=True)
    assert results_of(tmp_path / "py") == results_of(tmp_path / "cli")
    assert json.loads((tmp_path / "py" / "verify.json").read_text()) == \
        json.loads((tmp_path / "cli" / "verify.json").read_text())
    assert py.json["chosen"].get("by") == "verify" or py.json["verify"]["verified"]["d_f"] == py.chosen["d_f"]
    with pytest.raises(ff.InputError, match=r"^verify\.within: "):
        ff.design(job_dir / "job.yaml", verify={"within": 2})
    with pytest.raises(ff.InputError, match=r"^verify: unknown key 'grasp'"):
        ff.design(job_dir / "job.yaml", verify={"grasp": 2})


@pytest.mark.skipif(not ff.HAVE_CAD, reason="built without OpenCASCADE")
def test_write_fingers(run, tmp_path):
    out = ff.write_fingers(run, tmp_path / "fingers")
    assert any(out.rglob("*.step"))


def test_no_design_chosen_is_a_result(tmp_path):
    # A part wider than the gripper opens: every pose fails the stroke check.
    from conftest import extrude_polygon, rectangle_polygon, write_stl
    write_stl(tmp_path / "wide.stl", *extrude_polygon(rectangle_polygon(200, 200), 0, 10))
    r = ff.design({"parts": [{"name": "wide", "file": str(tmp_path / "wide.stl"), "mass": 100}]})
    assert r.chosen is None and r.chosen_index is None and r.best_grasps == {}
    assert "wide" in r.why_none and np.isnan(r.fs).all()
    assert "no design" in repr(r)


def test_errors(job_dir, tmp_path):
    with pytest.raises(ff.InputError, match=r"^threads:"):
        ff.design(job_dir / "job.yaml", threads=-1)
    with pytest.raises(ff.InputError, match=r"^lp:"):
        ff.design(job_dir / "job.yaml", lp="simplex")
    with pytest.raises(ff.InputError, match="parts\\[0\\] 'a'.*nope.stl"):
        ff.design(ff.Job({"parts": [{"name": "a", "file": "nope.stl", "mass": 10}]}, base_dir=tmp_path))
    with pytest.raises(ff.InputError, match="max-poses|evaluations"):
        ff.design(job_dir / "job.yaml", max_poses=10)


@pytest.mark.skipif(not ff.HAVE_SIM, reason="built without the sim module")
def test_validate_gives_the_clis_validation(run, cli, tmp_path):
    import shutil
    a, b = tmp_path / "py", tmp_path / "cli"
    shutil.copytree(run.out, a)
    shutil.copytree(run.out, b)
    v = ff.validate(a, samples=0, cycles=0, chosen_only=True)
    assert "validation of run" in v.pop("summary_text")
    subprocess.run([str(cli), "validate", str(b), "--samples", "0", "--cycles", "0", "--chosen-only", "--quiet"],
                   check=True, capture_output=True)
    assert v == json.loads((a / "validation.json").read_text()) == json.loads((b / "validation.json").read_text())
    assert [p["name"] for p in v["parts"]] == run.parts
    with pytest.raises(ff.InputError):
        ff.validate(tmp_path / "nowhere")
