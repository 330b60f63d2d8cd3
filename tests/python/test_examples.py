"""examples/*.py run as a user would run them (docs that run: CONVENTIONS habit 14)."""
import importlib.util
import os
import subprocess
import sys

from conftest import ROOT


def run_example(name, *args, cwd):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, str(ROOT / "examples" / name), *map(str, args)], cwd=cwd, env=env,
                          check=True, capture_output=True, encoding="utf-8")


def test_score_grasps(job_dir, tmp_path):
    r = run_example("score_grasps.py", job_dir / "parts" / "rect.stl", "--grasps", "20000", cwd=tmp_path)
    assert "20000 grasps scored" in r.stdout and "grasp " in r.stdout


def test_design_folder(job_dir, tmp_path):
    r = run_example("design_folder.py", job_dir / "parts", "--out", tmp_path / "out", cwd=tmp_path)
    assert "3 parts" in r.stdout
    assert (tmp_path / "out" / "result.json").exists()
    if importlib.util.find_spec("matplotlib") is None:
        assert "no plot" in r.stdout
    else:
        assert (tmp_path / "out" / "fs.png").stat().st_size > 0
