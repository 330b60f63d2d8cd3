# Type stubs of fingerforge._core, the compiled half of the package (python/src/*.cpp). Use the
# fingerforge package's API (fingerforge/__init__.py); what it re-exports from here is Part,
# InputError and Interrupted.
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
git_revision: str
have_sim: bool
have_cad: bool
check_names: Tuple[str, ...]
lp_status_names: Tuple[str, ...]
default_max_poses: int

_Path = Union[str, os.PathLike[str]]

class InputError(ValueError):
    """Bad input: the message names the file or field, what was expected and what was found."""

class Interrupted(RuntimeError):
    """A design run stopped at a caller's request; what it computed is in its results store."""

class Part:
    """A part loaded, validated and moved to its object frame O (origin at the COM, +z towards the
    gripper; mm). The geometry arrays are read-only views of the part's own storage."""
    @property
    def vertices(self) -> npt.NDArray[np.float64]:
        """(n, 3) mm, frame O: the mesh's vertices (empty for a point cloud)."""
    @property
    def faces(self) -> npt.NDArray[np.uint32]:
        """(m, 3): the triangles' vertex indices, outward by the right-hand rule."""
    @property
    def points(self) -> npt.NDArray[np.float64]:
        """(n, 3) mm, frame O: a point cloud's points (empty for a mesh)."""
    @property
    def normals(self) -> npt.NDArray[np.float64]:
        """(n, 3): a point cloud's outward unit normals (empty for a mesh)."""
    @property
    def source(self) -> str: ...
    @property
    def format(self) -> str:
        """'STL', 'OBJ', 'PLY', 'OFF', '3MF', 'STEP' or 'IGES'."""
    @property
    def is_point_cloud(self) -> bool: ...
    @property
    def units(self) -> str: ...
    @property
    def scale(self) -> float: ...
    @property
    def volume(self) -> float:
        """mm³."""
    @property
    def mass(self) -> Optional[float]:
        """The mass given to load_part (g), or None."""
    @property
    def com(self) -> npt.NDArray[np.float64]:
        """(3,) the centre of mass in the file's axes, mm (after units and scale): O's origin."""
    @property
    def com_given(self) -> bool: ...
    @property
    def inertia(self) -> Optional[npt.NDArray[np.float64]]:
        """(3, 3) g·mm² about the COM in O's axes for a uniform density of the given mass; None without a mass."""
    @property
    def inertia_per_density(self) -> npt.NDArray[np.float64]:
        """(3, 3) mm⁵ about the COM in O's axes."""
    @property
    def R_OF(self) -> npt.NDArray[np.float64]:
        """(3, 3) the rotation from the file's axes to O's."""
    @property
    def bbox_min(self) -> npt.NDArray[np.float64]: ...
    @property
    def bbox_max(self) -> npt.NDArray[np.float64]: ...
    @property
    def extents(self) -> npt.NDArray[np.float64]:
        """(3,) the bounding box's extents in O, mm."""
    @property
    def z_top(self) -> float: ...
    @property
    def bodies(self) -> int: ...
    @property
    def warnings(self) -> List[Tuple[str, str]]:
        """The load's warnings as (code, message)."""

def load_part(path: _Path, *, units: Optional[str] = ..., scale: float = ..., up: str = ...,
              rotate_deg: Optional[Sequence[float]] = ..., com: Optional[Sequence[float]] = ...,
              mass: Optional[float] = ..., chordal_deflection: Optional[float] = ...,
              angular_deflection: Optional[float] = ...) -> Part: ...

def quality(points: npt.ArrayLike, normals: npt.ArrayLike, mu: float, *, bbox: Optional[Sequence[float]] = ...,
            d_f_max: Optional[float] = ..., cone_edges: int = ..., torque_scale: Optional[float] = ...,
            epsilon: bool = ..., lp: str = ..., threads: int = ..., hold_json: Optional[str] = ...,
            hold_points: Optional[npt.ArrayLike] = ..., hold_x_g: Optional[npt.ArrayLike] = ...,
            hold_load_point: Optional[npt.ArrayLike] = ...) -> Dict[str, npt.NDArray[Any]]: ...

class _Job:
    @staticmethod
    def read(path: _Path) -> "_Job": ...
    @staticmethod
    def parse(text: str, source: str, base_dir: _Path) -> "_Job": ...
    @property
    def path(self) -> str: ...
    @property
    def method(self) -> str: ...
    def settings_json(self) -> str: ...
    def parts(self) -> List[Dict[str, Any]]: ...
    def designs(self) -> List[Dict[str, Any]]: ...
    def estimate(self) -> Dict[str, Any]: ...

def default_job_yaml() -> str: ...

class _Run:
    def result_json(self) -> str: ...
    def summary(self) -> str: ...
    def pose_table(self, feasible_only: bool = ...) -> Dict[str, npt.NDArray[Any]]: ...
    def design_table(self) -> Dict[str, Any]: ...
    @property
    def chosen(self) -> Optional[int]: ...
    @property
    def run_id(self) -> int: ...
    @property
    def db_path(self) -> str: ...
    @property
    def out_dir(self) -> str: ...
    @property
    def computed_rows(self) -> int: ...
    @property
    def reused_rows(self) -> int: ...
    @property
    def parts(self) -> List[str]: ...
    @property
    def theta(self) -> List[float]: ...
    @property
    def y_o(self) -> List[float]: ...
    @property
    def warnings(self) -> List[Tuple[str, str]]: ...
    @property
    def times(self) -> Dict[str, float]: ...
    def write_fingers(self, out: _Path) -> Tuple[bool, str]: ...

def design(job: _Job, out: _Path, db: Optional[_Path], write_outputs: bool, keep_pose_checks: bool, threads: int, lp: str,
           max_poses: Optional[int], fingers: bool, report: bool, pdf: bool, verify: Optional[Dict[str, Any]],
           progress: Optional[Callable[[str, int, int], None]]) -> _Run: ...

def report(db: _Path, out: _Path, run: Optional[int] = ..., pdf: bool = ...) -> Dict[str, Any]: ...

def validate(result_dir: _Path, db: Optional[_Path], threads: int, samples: Optional[int], cycles: Optional[int],
             grip_force: Optional[float], load: Optional[float], chosen_only: bool,
             write_file: bool) -> Tuple[str, str]: ...
