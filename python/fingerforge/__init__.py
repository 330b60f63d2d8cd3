"""fingerforge from Python: load parts, score grasps, design gripper fingertips.

The library (Hota et al. 2024, made exact in the project's SPEC) behind a small API:

- :func:`load_part` — a part loaded, validated and framed (:class:`Part`), its geometry as
  read-only NumPy views of the library's own storage;
- :func:`quality` — the measures of ``fingerforge quality`` for one grasp or ``(N, 3, 3)``
  arrays of grasps, the loop in C++ (parallel, deterministic, GIL released);
- :class:`Job` — a design job from a YAML file, YAML text or a dict (the library's job reader);
- :func:`design` — the design run (``fingerforge design``), giving a :class:`Result`;
- :func:`write_fingers`, :func:`report`, :func:`validate` — the run's fingers, report and
  MuJoCo validation.

Bad input raises :class:`InputError` (a ``ValueError``) with the library's message, which names
the file or field. Ctrl-C during :func:`design` or :func:`quality` raises ``KeyboardInterrupt``;
a design run's results store then holds what it computed, and a rerun reuses it.
See docs/python.md.
"""
from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import InputError, Interrupted, Part

# The compiled types under the package's name, as users see and import them.
for _t in (InputError, Interrupted, Part):
    _t.__module__ = __name__
del _t

__version__: str = _core.__version__
__all__ = [
    "InputError", "Interrupted", "Part", "load_part", "Quality", "quality", "Job", "Result", "design",
    "write_fingers", "report", "validate", "default_job_yaml", "CHECK_NAMES", "LP_STATUS_NAMES",
    "HAVE_SIM", "HAVE_CAD",
]

#: The pose checks by their stored value (``Result.poses["check"]``): 0 is "feasible".
CHECK_NAMES: Tuple[str, ...] = tuple(_core.check_names)
#: The LP's statuses by value (``Quality.lp_status`` holds the names).
LP_STATUS_NAMES: Tuple[str, ...] = tuple(_core.lp_status_names)
#: Built with the MuJoCo validation (:func:`validate`) and with OpenCASCADE (:func:`write_fingers`).
HAVE_SIM: bool = bool(_core.have_sim)
HAVE_CAD: bool = bool(_core.have_cad)

PathLike = Union[str, "os.PathLike[str]"]


def load_part(path: PathLike, *, units: Optional[str] = None, scale: float = 1.0, up: str = "+z",
              rotate_deg: Optional[Sequence[float]] = None, com: Optional[Sequence[float]] = None,
              mass: Optional[float] = None, chordal_deflection: Optional[float] = None,
              angular_deflection: Optional[float] = None) -> Part:
    """Loads, validates and frames a part file (STL, OBJ, PLY, OFF, 3MF, STEP, IGES).

    As ``fingerforge inspect`` and a job's part entry (docs/part-model.md): ``units`` ("mm",
    "cm", "m", "in") for formats without units, then ``scale``, then ``up`` (the file axis that
    becomes +z: "+x" … "-z") and ``rotate_deg`` (Rx, Ry, Rz in degrees); ``com`` is the centre
    of mass in the file's frame and units (needed for open meshes and point clouds); ``mass``
    (g) gives :attr:`Part.inertia`. The deflections (mm, rad) tessellate STEP and IGES.
    Raises :class:`InputError` naming the file or argument.
    """
    return _core.load_part(os.fspath(path), units=units, scale=scale, up=up,
                           rotate_deg=None if rotate_deg is None else [float(x) for x in rotate_deg],
                           com=None if com is None else [float(x) for x in com], mass=mass,
                           chordal_deflection=chordal_deflection, angular_deflection=angular_deflection)


@dataclass(frozen=True)
class Quality:
    """The measures of ``fingerforge quality`` (docs/quality.md) for each grasp.

    Every field is an array of shape ``(N,)``, or a scalar when :func:`quality` was given one
    grasp. ``d`` and ``q_fc`` are NaN where the LP did not solve (``lp_status`` says why), as
    the CLI's JSON has null; ``q_v`` and ``v_std`` are NaN without ``bbox`` and ``d_f_max``;
    ``epsilon`` is NaN unless asked for and possible. With ``hold``: ``f_req`` (N; NaN where the
    hold LP did not solve, +inf where no force holds), ``q_hold`` and ``hold_status``; else None.
    With ``hold["tip_stiffness"]`` (N/mm): ``f_req_close``, the hold LP with the close's split
    (docs/quality.md "Hold"; the CLI's ``hold.close.f_req``); else None.
    """

    rank: Any
    force_closure: Any
    d: Any
    q_fc: Any
    q_com: Any
    q_v: Any
    v: Any
    v_std: Any
    epsilon: Any
    lp_status: Any
    f_req: Any = None
    q_hold: Any = None
    hold_status: Any = None
    f_req_close: Any = None

    def to_dict(self) -> Dict[str, Any]:
        """The fields as a dict (of arrays, or of scalars for one grasp); without hold, no hold fields."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__ if getattr(self, k) is not None}

    def to_pandas(self):
        """A pandas DataFrame, a row per grasp (needs pandas)."""
        import pandas as pd

        return pd.DataFrame({k: np.atleast_1d(v) for k, v in self.to_dict().items()})


def quality(points: Any, normals: Any, mu: float, *, bbox: Optional[Sequence[float]] = None,
            d_f_max: Optional[float] = None, cone_edges: int = 8, torque_scale: Optional[float] = None,
            epsilon: bool = False, lp: str = "in-house", threads: int = 0,
            hold: Optional[Mapping[str, Any]] = None) -> Quality:
    """The grasp measures of three (or four) contacts, for one grasp or many.

    ``points`` and ``normals``: ``(3, 3)`` / ``(4, 3)`` for one grasp, ``(N, 3, 3)`` /
    ``(N, 4, 3)`` for N; mm, frame O, inward normals (any length but zero). ``mu``: Coulomb
    friction. ``bbox`` ([L_x, L_y], mm) and ``d_f_max`` (mm) give Q_v against the standard
    grasp; ``epsilon=True`` adds the Ferrari–Canny ε (``cone_edges`` m, ``torque_scale`` ρ;
    milliseconds per grasp). ``lp``: "in-house" or "clp". ``threads``: 0 for all cores. The
    results are the same on any thread count. Raises :class:`InputError` naming the field, or
    the first bad grasp by index.

    ``hold`` adds SPEC §11.3's hold LP, F_req and Q_hold, with the keys of the CLI's "hold"
    object (docs/quality.md): ``mass`` (g, required), ``gravity``, ``load`` (N), ``grip_force``
    (N), ``torsion`` (mm), ``fingers`` (per contact, 1 or 2), ``x_g`` and ``load_point`` — each
    ``[x, y, z]`` for every grasp or an ``(N, 3)`` array, one per grasp; unset, x_g is finger 1's
    mean normal and the load point the farthest of ``points`` (e.g. ``part.vertices``) from the
    contacts, else the COM (the origin), as the CLI derives them. ``tip_stiffness`` (N/mm) adds
    ``f_req_close``.
    """
    p = np.asarray(points, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    single = p.ndim == 2
    if single:
        p, n = p[np.newaxis], n[np.newaxis]
    hold_args: Dict[str, Any] = {}
    if hold is not None:
        h = dict(hold)
        pts = h.pop("points", None)
        hold_args["hold_points"] = None if pts is None else np.asarray(pts, dtype=np.float64).reshape(-1, 3)
        for key in ("x_g", "load_point"):
            if key in h and np.ndim(h[key]) == 2:  # one per grasp
                hold_args["hold_" + key] = np.asarray(h.pop(key), dtype=np.float64)
        hold_args["hold_json"] = json.dumps(_plain(h))
    out = _core.quality(p, n, float(mu), bbox=None if bbox is None else [float(x) for x in bbox],
                        d_f_max=d_f_max, cone_edges=cone_edges, torque_scale=torque_scale, epsilon=epsilon,
                        lp=lp, threads=threads, **hold_args)
    out["lp_status"] = np.asarray(LP_STATUS_NAMES, dtype=object)[out["lp_status"]]
    if "hold_status" in out:
        out["hold_status"] = np.asarray(LP_STATUS_NAMES, dtype=object)[out["hold_status"]]
    if single:
        out = {k: (v[0].item() if hasattr(v[0], "item") else v[0]) for k, v in out.items()}
    return Quality(**out)


class Job:
    """A design job (docs/job-file.md), read and validated by the library's own job reader.

    ``Job(source)`` takes a path (``pathlib.Path``, or a ``str`` naming an existing file), YAML
    text, or a dict with the job file's keys; or use :meth:`from_file`, :meth:`from_yaml`,
    :meth:`from_dict`. A dict is written as JSON (which is YAML) and read by the same reader,
    so that an error names the field as it would in a file. Relative part files resolve
    against the job file's folder, or ``base_dir`` (default: the working folder) for text and
    dicts. Raises :class:`InputError`.
    """

    def __init__(self, source: Union[PathLike, str, Mapping[str, Any]], *, base_dir: Optional[PathLike] = None):
        if isinstance(source, Mapping):
            job = Job.from_dict(source, base_dir=base_dir)
        elif isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source
                                                 and os.path.isfile(source)):
            job = Job.from_file(source)
        elif isinstance(source, str):
            job = Job.from_yaml(source, base_dir=base_dir)
        else:
            raise TypeError(f"Job: expected a path, YAML text or a dict, found {type(source).__name__}")
        self._job, self._from_file = job._job, job._from_file

    @classmethod
    def _of(cls, core_job: Any, from_file: bool) -> "Job":
        j = cls.__new__(cls)
        j._job, j._from_file = core_job, from_file
        return j

    @classmethod
    def from_file(cls, path: PathLike) -> "Job":
        """Reads a job file; errors start ``<file>:<line>: <field>: ``."""
        return cls._of(_core._Job.read(os.fspath(path)), True)

    @classmethod
    def from_yaml(cls, text: str, *, base_dir: Optional[PathLike] = None, source: str = "<yaml>") -> "Job":
        """Reads job text; ``source`` names it in errors."""
        return cls._of(_core._Job.parse(text, source, os.fspath(base_dir or os.getcwd())), False)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, base_dir: Optional[PathLike] = None, source: str = "<dict>") -> "Job":
        """Reads a dict of the job file's keys (lists, dicts, numbers, strings, None)."""
        text = json.dumps(_plain(data), indent=1, ensure_ascii=False)
        return cls.from_yaml(text, base_dir=base_dir, source=source)

    @property
    def path(self) -> Optional[Path]:
        """The job file, or None for text and dicts."""
        # The library keeps the source's name ("<dict>") as a text job's path, for its messages.
        return Path(self._job.path) if self._from_file else None

    @property
    def method(self) -> str:
        """"physical" (the default) or "paper"."""
        return self._job.method

    @property
    def parts(self) -> List[Dict[str, Any]]:
        """Each part's name, resolved file, mass (g), friction, units and up axis."""
        return self._job.parts()

    @property
    def designs(self) -> List[Dict[str, Any]]:
        """The design space, in its fixed order: d_f, offset, tips_1, d_1, tip_depth (mm)."""
        return self._job.designs()

    def settings(self) -> Dict[str, Any]:
        """Every setting, defaults included, as result.json's "settings" has them."""
        return json.loads(self._job.settings_json())

    def estimate(self) -> Dict[str, Any]:
        """The run's size: parts, designs, poses, evaluations, memory and store bytes, and the CLI's line."""
        return self._job.estimate()

    def __repr__(self) -> str:
        where = f" {self.path}" if self.path else ""
        return f"<fingerforge.Job{where}: {len(self.parts)} parts, {len(self.designs)} designs, {self.method}>"


def _plain(x: Any) -> Any:
    # JSON-able values from what a user may put in a job dict (paths, tuples, NumPy scalars).
    if isinstance(x, Mapping):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return x


def default_job_yaml() -> str:
    """A complete job with every default, commented (``fingerforge design --print-defaults``)."""
    return _core.default_job_yaml()


class Result:
    """A design run's results (``fingerforge design``; docs/result-json.md).

    - :attr:`json` — result.json as a dict (the same content the CLI writes);
    - :attr:`chosen` — the chosen design (d_f, offset, tips_1, d_1, tip_depth, fs) or None;
    - :attr:`best_grasps` — the chosen design's best grasp per part, by part name;
    - :attr:`designs` — per design, arrays: parameters, ``feasible_for_set``, ``fs`` (NaN when
      infeasible), ``best_pose``/``worst_pose``/``feasible_count`` of shape (designs, parts);
    - :attr:`poses` — the per-pose table, a dict of equal-length arrays (part, design, pose,
      theta, theta_grid, y_o, check, q_fc, q_com, q_r, q_v, q_net, v, f_req, q_hold; measures NaN
      for rejected poses); :meth:`poses_frame` / :meth:`to_pandas` as a DataFrame;
    - :attr:`db`, :attr:`out`, :attr:`run_id`, :attr:`computed_rows`, :attr:`reused_rows`,
      :attr:`times`, :meth:`summary`.
    """

    def __init__(self, run: Any, *, out: Optional[Path], db: Optional[Path]):
        self._run = run
        self.out: Optional[Path] = out
        self.db: Optional[Path] = db
        self.json: Dict[str, Any] = json.loads(run.result_json())
        self.parts: List[str] = list(run.parts)
        self.theta = np.asarray(run.theta)
        self.y_o = np.asarray(run.y_o)
        self._designs: Optional[Dict[str, Any]] = None
        self._poses: Optional[Dict[str, np.ndarray]] = None

    @property
    def run_id(self) -> int:
        """The run's id in its results store."""
        return self._run.run_id

    @property
    def computed_rows(self) -> int:
        """(part, design, pose) evaluations computed by this run."""
        return self._run.computed_rows

    @property
    def reused_rows(self) -> int:
        """… and those taken from the results store."""
        return self._run.reused_rows

    @property
    def times(self) -> Dict[str, float]:
        """Seconds per stage: load_s, search_s, store_s, output_s, total_s (and fingers_s, report_s)."""
        return self._run.times

    @property
    def warnings(self) -> List[Tuple[str, str]]:
        """Run-level warnings as (code, message), e.g. a migrated store."""
        return self._run.warnings

    @property
    def chosen_index(self) -> Optional[int]:
        """The chosen design's index into :attr:`designs`, or None."""
        return self._run.chosen

    @property
    def chosen(self) -> Optional[Dict[str, Any]]:
        """The chosen design and its FS, or None when no design grasps every part."""
        i = self.chosen_index
        if i is None:
            return None
        d = self.designs
        out = {k: d[k][i].item() for k in ("d_f", "offset", "tips_1", "tip_depth")}
        out["d_1"] = None if np.isnan(d["d_1"][i]) else float(d["d_1"][i])
        out["fs"] = float(d["fs"][i])
        return out

    @property
    def why_none(self) -> Optional[str]:
        """Why no design was chosen (which part, which check), or None."""
        return self.json.get("why_none")

    @property
    def best_grasps(self) -> Dict[str, Optional[Dict[str, Any]]]:
        """The chosen design's best grasp per part (result.json's GRASP: theta, y_o, measures, contacts)."""
        i = self.chosen_index
        if i is None:
            return {}
        return {p["name"]: p["best"] for p in self.json["designs"][i]["parts"]}

    @property
    def designs(self) -> Dict[str, Any]:
        """Per design, arrays: d_f, offset, tips_1, d_1 (NaN with one tip), tip_depth, feasible_for_set,
        fs (NaN when infeasible); (designs, parts) arrays best_pose, worst_pose (-1: none),
        feasible_count; and why_infeasible, a list."""
        if self._designs is None:
            self._designs = self._run.design_table()
        return self._designs

    @property
    def fs(self) -> np.ndarray:
        """FS per design (NaN where the design is not feasible for every part)."""
        return self.designs["fs"]

    @property
    def poses(self) -> Dict[str, np.ndarray]:
        """The per-pose table: equal-length arrays, a row per (part, design, pose) in that order —
        part, design, pose, theta, theta_grid, y_o, check (CHECK_NAMES), q_fc, q_com, q_r, q_v, q_net,
        v, f_req, q_hold (NaN for rejected poses). Built on first use (15 columns of 8 bytes or less
        per pose: use feasible_poses() for a large run)."""
        if self._poses is None:
            self._poses = self._run.pose_table(False)
        return self._poses

    def feasible_poses(self) -> Dict[str, np.ndarray]:
        """The per-pose table's feasible rows only (built without the rejected ones)."""
        return self._run.pose_table(True)

    def poses_frame(self, feasible_only: bool = False):
        """The per-pose table as a pandas DataFrame, with part names and check names (needs pandas)."""
        import pandas as pd

        t = self.feasible_poses() if feasible_only else self.poses
        df = pd.DataFrame(t)
        df["part_name"] = pd.Categorical.from_codes(df["part"], categories=self.parts)
        df["check_name"] = pd.Categorical.from_codes(df["check"], categories=list(CHECK_NAMES))
        return df

    to_pandas = poses_frame

    def summary(self) -> str:
        """The closing summary the CLI prints."""
        return self._run.summary()

    def __repr__(self) -> str:
        c = self.chosen
        what = f"chosen d_f = {c['d_f']:g} mm, FS = {c['fs']:.4f}" if c else "no design chosen"
        return f"<fingerforge.Result run {self.run_id}: {len(self.parts)} parts, {len(self.fs)} designs, {what}>"


ProgressCallback = Callable[[str, int, int], None]


def design(job: Union[Job, PathLike, str, Mapping[str, Any]], out: Optional[PathLike] = None,
           db: Optional[PathLike] = None, *, threads: int = 0, lp: str = "in-house",
           max_poses: Optional[int] = None, fingers: bool = False, report: bool = False, pdf: bool = False,
           verify: Union[bool, int, Mapping[str, Any]] = False,
           progress: Optional[ProgressCallback] = None) -> Result:
    """Runs a design job: every grasp pose on every part for every fingertip design.

    As ``fingerforge design JOB --out OUT [--db DB] --no-fingers --no-report`` by default (the
    same results store, reuse of stored rows, result.json and CSV tables in ``out``);
    ``fingers``/``report``/``pdf`` add the finger files and the report as the CLI does. With
    ``out=None`` nothing is written: the store is ``db`` if given, else a temporary one removed
    afterwards. ``progress(stage, done, total)`` is called with stage "load" or "search", from
    worker threads (holding the GIL); an exception it raises stops the run and is re-raised.
    The GIL is released while the run works; Ctrl-C stops it at the next chunk of θ with what
    was computed stored, and raises ``KeyboardInterrupt``. Same job and seed, same results on
    any thread count. Raises :class:`InputError` for a bad job or argument.

    ``verify`` is ``design --verify`` (docs/validation.md; needs the sim module): True, K (the
    grasps per part), or a dict of ``grasps`` (K, 3), ``within`` (a share of the best FS, 0.05;
    the CLI's --verify-within is in percent), ``max_designs`` (5) and ``cycles`` (5). The chosen
    design is then the verified one, and result.json's "verify" says how it was chosen.
    """
    if verify is True:
        verify = {}
    elif verify is False or verify is None:
        verify = None
    elif isinstance(verify, int):
        verify = {"grasps": verify}
    if not isinstance(job, Job):
        job = Job(job)
    if out is None and (fingers or report):
        raise InputError("out: the fingers and the report need an output folder")
    tmp = None
    try:
        if out is None:
            tmp = tempfile.TemporaryDirectory(prefix="fingerforge-")
            out_dir = Path(tmp.name)
            db_path = Path(db) if db is not None else out_dir / "fingerforge.db"
        else:
            out_dir = Path(out)
            db_path = Path(db) if db is not None else out_dir / "fingerforge.db"
        # A temporary store is gone once this returns: the run keeps every pose's check in memory
        # for Result.poses (a byte per pose); otherwise they are read from the store.
        temporary = out is None and db is None
        run = _core.design(job._job, os.fspath(out_dir), os.fspath(db_path), out is not None, temporary, threads, lp,
                           max_poses, fingers, report, pdf, None if verify is None else dict(verify), progress)
        return Result(run, out=None if out is None else out_dir, db=None if (out is None and db is None) else db_path)
    finally:
        if tmp is not None:
            tmp.cleanup()


def write_fingers(result: Result, out: PathLike) -> Path:
    """Writes the chosen design's fingers (STEP, STL, 3MF, preview.png) into ``out`` and stores
    their preview with the run. Needs OpenCASCADE (:data:`HAVE_CAD`) and a chosen design;
    :class:`InputError` otherwise, or when the design cannot be built (the library's reason)."""
    if result.db is None:
        raise InputError("write_fingers: the run's results store was temporary (give design() a db or out)")
    ok, line = result._run.write_fingers(os.fspath(out))
    if not ok:
        raise InputError(line or "write_fingers: no design was chosen, so there are no fingers to write")
    return Path(out)


def report(db: PathLike, out: PathLike, *, run: Optional[int] = None, pdf: bool = False) -> Dict[str, Any]:
    """Draws a finished run's report (report.html and figures/) from its results store, as
    ``fingerforge report DB --out OUT [--run ID] [--pdf]``; ``run`` defaults to the latest
    finished run. Returns run_id, html, files and figures."""
    return _core.report(os.fspath(db), os.fspath(out), run=run, pdf=pdf)


def validate(result: Union[Result, PathLike], *, db: Optional[PathLike] = None, threads: int = 0,
             samples: Optional[int] = None, cycles: Optional[int] = None, grip_force: Optional[float] = None,
             load: Optional[float] = None, chosen_only: bool = False, write_file: bool = True) -> Dict[str, Any]:
    """Tries the run's chosen, best-ε and worst grasps in MuJoCo (``fingerforge validate``;
    docs/validation.md) and returns validation.json as a dict, with its summary under
    "summary_text". ``result``: a :class:`Result` that wrote its outputs, or a result folder.
    Only when built with the sim module (:data:`HAVE_SIM`)."""
    if not HAVE_SIM:
        raise RuntimeError("validate: this fingerforge was built without the sim module (MuJoCo)")
    if isinstance(result, Result):
        if result.out is None:
            raise InputError("validate: the run wrote no result folder (give design() an out)")
        if db is None:
            db = result.db
        result = result.out
    text, summary = _core.validate(os.fspath(result), None if db is None else os.fspath(db), threads, samples,
                                   cycles, grip_force, load, chosen_only, write_file)
    out = json.loads(text)
    out["summary_text"] = summary
    return out
