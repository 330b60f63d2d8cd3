"""fingerforge.Job: a file, YAML text and a dict read by the library's one job reader, so that
their settings are equal and their errors name the field identically."""
import json
import re

import pytest

import fingerforge as ff
from conftest import JOB_YAML, PARTS


def job_dict():
    return {"finger": {"d_f": [5, 11, 17, 25]},
            "parts": [{"name": n, "file": f"parts/{n}.stl", "mass": 100} for n in PARTS]}


def test_a_file_text_and_a_dict_are_the_same_job(job_dir):
    a = ff.Job(job_dir / "job.yaml")
    b = ff.Job(JOB_YAML, base_dir=job_dir)
    c = ff.Job(job_dict(), base_dir=job_dir)
    d = ff.Job(str(job_dir / "job.yaml"))
    assert a.path == job_dir / "job.yaml" and b.path is None
    assert a.settings() == b.settings() == c.settings() == d.settings()
    assert a.parts == b.parts == c.parts
    assert [p["name"] for p in a.parts] == list(PARTS)
    assert a.parts[0]["file"] == job_dir / "parts" / "ellipse.stl"
    assert [x["d_f"] for x in a.designs] == [5, 11, 17, 25]
    assert a.method == "physical"
    assert a.estimate()["evaluations"] == 3 * 4 * 63 * 21
    assert "3 parts" in a.estimate()["text"]


def test_every_default_reads_back(job_dir):
    # The printed defaults (with their example part) are the defaults a dict leaves out.
    j = ff.Job(ff.default_job_yaml(), base_dir=job_dir)
    parts = [{"name": p["name"], "file": str(p["file"]), "mass": p["mass"]} for p in j.parts]
    assert j.settings() == ff.Job({"parts": parts}).settings()


def strip_place(message):
    # "<source>:<line>: field: …" → "field: …"
    return re.sub(r"^[^:]*:\d+: ", "", message)


@pytest.mark.parametrize("bad_key, bad_value, field", [
    (("parts", 0, "mass"), "heavy", "parts[0].mass"),
    (("finger", "d_f"), "wide", "finger.d_f"),
    (("quality", "seeed"), 3, "quality.seeed"),
])
def test_errors_name_the_field_as_a_file_does(job_dir, tmp_path, bad_key, bad_value, field):
    d = job_dict()
    node = d
    for k in bad_key[:-1]:
        node = node[k] if isinstance(k, int) else node.setdefault(k, {})
    node[bad_key[-1]] = bad_value
    with pytest.raises(ff.InputError) as from_dict:
        ff.Job(d, base_dir=job_dir)
    assert str(from_dict.value).startswith("<dict>:")
    (tmp_path / "bad.yaml").write_text(json.dumps(d))
    with pytest.raises(ff.InputError) as from_file:
        ff.Job(tmp_path / "bad.yaml")
    assert field in str(from_dict.value)
    assert strip_place(str(from_dict.value)) == strip_place(str(from_file.value))


def test_a_missing_file_names_it(tmp_path):
    with pytest.raises(ff.InputError, match="nope.yaml"):
        ff.Job.from_file(tmp_path / "nope.yaml")
    with pytest.raises(TypeError):
        ff.Job(42)


def test_every_key_of_the_job_file_goes_through_a_dict(job_dir):
    # default_job_yaml() spells out every key of docs/job-file.md; as a dict (JSON text to the
    # reader) it must give the same job, numbers and nulls included.
    yaml = pytest.importorskip("yaml")
    text = ff.default_job_yaml()
    d = yaml.safe_load(text)
    assert {"grasp_space", "finger", "gripper", "hold", "quality", "baseline", "optimiser", "parts"} <= set(d)
    assert ff.Job(d, base_dir=job_dir).settings() == ff.Job(text, base_dir=job_dir).settings()
