"""Type stub of the compiled core walktune._native: BVH, skeleton, gait, procedure, objective and
tuner, gait library, footstep planner and path walk, bone bases (tests/python/test_native_stub.py
checks that it names every public attribute of the module and nothing else).

Import it as ``from walktune.native import _native``, which checks the Python version first and
that the module's arrays read back under this NumPy.
Arrays are numpy float64; quaternions are (w, x, y, z); the core works in metres, Z up.
"""

import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

PathLike = Union[str, "os.PathLike[str]"]
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int32]

PYTHON_VERSION: str
__version__: str
# The pybind11 the module was built with ("2.10.3"); walktune.native checks its arrays read back.
PYBIND11_VERSION: str


class Error(ValueError):
    """Bad input to the core. str(e) == "file:line: message" (the parts that are known)."""

    file: str
    line: int
    message: str

    def __init__(self, what: str = "", file: str = "", line: int = 0, message: str | None = None) -> None: ...


class RawClip:
    """A BVH clip as written: file units and axes. Read-only."""

    @property
    def source(self) -> str: ...
    @property
    def joint_count(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def parents(self) -> List[int]: ...
    @property
    def offsets(self) -> FloatArray:
        """(J,3) rest offsets, file units."""
    @property
    def channels(self) -> List[List[str]]:
        """Per joint, e.g. ["Xposition", "Yposition", "Zposition", "Zrotation", "Yrotation", "Xrotation"]."""
    @property
    def first_channels(self) -> List[int]: ...
    @property
    def has_end_site(self) -> List[bool]: ...
    @property
    def end_sites(self) -> FloatArray:
        """(J,3) end-site offsets, file units; zero where none."""
    @property
    def frame_count(self) -> int: ...
    @property
    def frame_time(self) -> float: ...
    @property
    def fps(self) -> float: ...
    @property
    def channel_count(self) -> int: ...
    @property
    def values(self) -> FloatArray:
        """(F,C) motion values, a read-only view."""
    def find_joint(self, name: str) -> int: ...
    def replaced(self, offsets: Optional[FloatArray] = None, end_sites: Optional[FloatArray] = None,
                 values: Optional[FloatArray] = None, frame_time: Optional[float] = None) -> "RawClip":
        """A copy with new offsets, end sites, values (any frame count) or frame time; validated."""


class Clip:
    """A clip in metres, right-handed, Z up. Read-only arrays."""

    @property
    def source(self) -> str: ...
    @property
    def joint_count(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def parents(self) -> List[int]: ...
    @property
    def rest_translations(self) -> FloatArray:
        """(J,3) metres."""
    @property
    def rest_rotations(self) -> FloatArray:
        """(J,4) w, x, y, z."""
    @property
    def has_end_site(self) -> List[bool]: ...
    @property
    def end_sites(self) -> FloatArray:
        """(J,3) metres."""
    @property
    def frame_count(self) -> int: ...
    @property
    def fps(self) -> float: ...
    @property
    def unit_scale(self) -> float: ...
    @property
    def unit_detected(self) -> bool: ...
    @property
    def unit_evidence(self) -> Dict[str, Any]:
        """rule ("leg", "pelvis", "span", "given"), leg_length_units, pelvis_height_units, span_units, warnings."""
    @property
    def axis_up(self) -> str: ...
    @property
    def axis_forward(self) -> str: ...
    @property
    def up_evidence(self) -> Dict[str, Any]:
        """axis, rule ("motion", "given", "default"), agreement, warnings."""
    @property
    def warnings(self) -> List[str]: ...
    @property
    def axis_conversion(self) -> FloatArray:
        """(3,3) file -> core rotation."""
    @property
    def translations(self) -> FloatArray:
        """(F,J,3) local translations, metres (read-only view)."""
    @property
    def rotations(self) -> FloatArray:
        """(F,J,4) local pose rotations, w, x, y, z."""
    @property
    def raw(self) -> RawClip | None: ...
    @property
    def standing_rotations(self) -> FloatArray | None:
        """(J,4) standing world rotations the clip carries (w, x, y, z), or None (computed when needed)."""
    def model_positions(self) -> FloatArray:
        """(F,J,3) world positions, metres."""
    def model_transforms(self) -> Tuple[FloatArray, FloatArray]:
        """((F,J,3) world positions, (F,J,4) world orientations w, x, y, z)."""


class LimbRoles(TypedDict):
    hip: int
    knee: int
    ankle: int
    toe: int
    clavicle: int
    shoulder: int
    elbow: int
    wrist: int


RoleMap = TypedDict("RoleMap", {
    "preset": str, "pelvis": int, "spine": List[int], "neck": List[int], "head": int,
    "left": LimbRoles, "right": LimbRoles, "complete": bool, "missing": List[str],
})


class Contact(TypedDict):
    foot: str  # "L" or "R"
    start_frame: int
    end_frame: int
    position: List[float]


class Step(TypedDict):
    foot: str
    contact_frame: int
    step_length_m: float
    step_height_m: float
    rise_m: float


class Cycle(TypedDict):
    foot: str
    start_frame: int
    end_frame: int


class Gait(TypedDict):
    first_frame: int
    direction: List[float]
    speed_mps: float
    leg_length_m: float
    roles: RoleMap
    contacts: List[Contact]
    steps: List[Step]
    cycles: List[Cycle]


def read_bvh(path: PathLike) -> RawClip: ...
def parse_bvh(text: str, source: str = "") -> RawClip: ...
def write_bvh(raw: RawClip, path: PathLike) -> None: ...
def format_bvh(raw: RawClip) -> str: ...
def detect_units(raw: RawClip, axis_up: str = "") -> Dict[str, Any]: ...
def detect_up_axis(raw: RawClip) -> Dict[str, Any]: ...
def import_clip(raw: RawClip, unit_scale: float = 0.0, axis_forward: str = "", axis_up: str = "") -> Clip: ...
def role_presets() -> List[str]: ...
def map_roles(joint_names: List[str], parents: List[int], preset: str = "auto") -> RoleMap: ...
def standing_offsets(clip: Clip, preset: str = "auto") -> FloatArray:
    """(J,4) world rotations from each joint's rest frame to its standing-pose frame, w, x, y, z."""
def standing_positions(clip: Clip, preset: str = "auto") -> Tuple[FloatArray, FloatArray]:
    """World positions (J,3) of the joints and (J,3) of their end sites (a joint's own where it has
    none) in the clip's standing pose, metres, Z up."""
def analyze_gait(clip: Clip, preset: str = "auto", first_frame: int = -1, contact_speed_mps: float = 0.25,
                 contact_height_m: float = 0.06, min_contact_seconds: float = 0.06) -> Gait: ...
def leg_length(clip: Clip, preset: str = "auto") -> float:
    """Rest leg length (hip-knee + knee-ankle, mean of the sides), metres: the procedure's unit."""
def clip_from_rest(joint_names: List[str], parents: List[int], rest_translations: FloatArray,
                   rest_rotations: FloatArray, source: str = "rig") -> Clip:
    """A Clip of one rest frame from a rig's hierarchy (local offsets J,3 and orientations J,4)."""


# --- Procedure: the 194-parameter walk ------------------------------------------------------------

PARAM_COUNT: int           # 194
KEYFRAME_PARAM_COUNT: int  # 26
TIMING_PARAM_COUNT: int    # 168
CHANNEL_COUNT: int         # 21


class ParamRow(TypedDict, total=False):
    index: int
    name: str
    kind: str         # "keyframe" or "timing"
    unit: str         # "leg_length", "deg", "fraction" or "ease"
    lower: float
    upper: float
    default: float
    description: str
    channel: str      # timing rows only
    interval: int     # timing rows only, 0..3
    ease: str         # timing rows only, "in" or "out"


def param_table() -> List[ParamRow]:
    """The 194 walk parameters in vector order."""
def default_params() -> FloatArray:
    """Default values of the 194 parameters (a plausible relaxed walk), in vector order."""
def check_params(values: Sequence[float]) -> str:
    """'' when the 194 values are finite and within bounds, else what is wrong."""
def channel_names() -> List[str]:
    """Names of the 21 animated channels."""
def joint_pass_kernel() -> str:
    """The pose job's joint-pass kernel on this CPU: 'avx512', 'avx2' or 'sse2' (same results whichever)."""
def key_names() -> List[str]:
    """Names of the four keys of a cycle, in phase order."""
def synthesize(clip: Clip, values: Sequence[float], cycles: int, frames_per_cycle: int, fps: float,
               preset: str = "auto") -> Clip:
    """A walk on the clip's skeleton as a new Clip whose .raw is in the source file's layout."""


# --- Objective of eq. 1 and the annealer ----------------------------------------------------------

class ClipFit:
    """A clip prepared for fitting: joint roles, world positions, gait."""

    @property
    def source(self) -> str: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def fps(self) -> float: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def leg_length_m(self) -> float: ...
    @property
    def role_preset(self) -> str: ...
    @property
    def limb_joints(self) -> Dict[str, Any]: ...
    @property
    def cycles(self) -> List[Dict[str, Any]]:
        """Cycles of the gait analysis: foot, start_frame, end_frame, ..."""


class WalkObjective:
    """Eq. 1 on one gait cycle; calling it on 194 parameters is a full evaluation (GIL released) that
    becomes the current state."""

    def __call__(self, x: FloatArray) -> float: ...
    def reset(self, x: FloatArray) -> float: ...
    def propose(self, indices: List[int], values: List[float]) -> float: ...
    def accept(self) -> None: ...
    def hold(self, name: str, value: float) -> None: ...
    def report(self) -> Dict[str, Any]:
        """objective, mpjpe_m, max_joint_error_m, worst_joint, peak_error_m, joint_errors_m."""
    def local_poses(self) -> Tuple[FloatArray, FloatArray]:
        """(K,J,3) translations and (K,J,4) pose rotations w, x, y, z of the current state."""
    def procedure_positions(self) -> FloatArray: ...
    def fk_distance(self, translations: FloatArray, rotations: FloatArray, step_length_m: float) -> float: ...
    def fk_distance_repeat(self, repeats: int) -> float: ...
    def reset_repeat(self, x: FloatArray, repeats: int) -> float: ...
    def propose_repeat(self, repeats: int) -> float: ...
    @property
    def dimension(self) -> int: ...
    @property
    def parameter_names(self) -> List[str]: ...
    @property
    def lower(self) -> FloatArray: ...
    @property
    def upper(self) -> FloatArray: ...
    @property
    def state(self) -> FloatArray: ...
    @property
    def value(self) -> float: ...
    @property
    def frames_per_cycle(self) -> int: ...
    @property
    def joint_count(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def parents(self) -> List[int]: ...
    @property
    def weights(self) -> List[float]: ...
    @property
    def leg_length_m(self) -> float: ...
    @property
    def target_positions(self) -> FloatArray: ...
    @property
    def target_info(self) -> Dict[str, Any]: ...
    @property
    def rest_rotations_identity(self) -> bool: ...
    @property
    def fk_width(self) -> int:
        """Doubles per register of the FK kernel in use (2 SSE2, 4 AVX2, 8 AVX-512)."""


class CancelFlag:
    """Set it to stop a running anneal."""

    def __init__(self) -> None: ...
    def set(self) -> None: ...
    def clear(self) -> None: ...
    def is_set(self) -> bool: ...


def prepare_clip_fit(clip: Clip, role_preset: str = "auto") -> ClipFit: ...
def default_cycle(fit: ClipFit) -> int:
    """The steadiest cycle, whose last pose repeats its first most closely."""
def make_cycle_objective(fit: ClipFit, cycle: int, frames_per_cycle: int = 60, body: float = 1.0,
                         feet: float = 3.0, hands: float = 2.0, per_joint: List[float] = ...) -> WalkObjective: ...
def anneal(objective: WalkObjective, start: FloatArray, seed: int = 1, threads: int = 1, chains: int = 0,
           max_evaluations: int = 200000, time_limit_seconds: float = 0.0,
           progress: Optional[Callable[[Dict[str, Any]], Any]] = None, progress_hz: float = 10.0,
           cancel: Optional[CancelFlag] = None, options: Dict[str, float] = ...) -> Dict[str, Any]:
    """Simulated annealing from `start` (GIL released): best_x, best_f, evaluations, stop, ..."""


# --- Gait library ----------------------------------------------------------------------------------

class LibraryQueryCursor:
    """The last face a query ended in: a hint for the next query along a path."""

    def __init__(self) -> None: ...
    def reset(self) -> None: ...


class LibraryAnswer(TypedDict):
    values: FloatArray
    sample_ids: List[int]
    site_indices: List[int]
    weights: List[float]
    # outside_hull, single_site, two_sites, collinear, on_vertex, on_edge, merged_site,
    # natural_fell_back_to_barycentric
    flags: List[str]
    outside_hull: bool
    hull_distance: float
    answered_at: List[float]


class GaitLibraryIndex:
    """Delaunay triangulation of gait samples over (step length, step height) in leg lengths."""

    def __init__(self, ids: IntArray, sites: FloatArray, values: FloatArray, merge_distance: float = 0.001,
                 min_axis_scale: float = 0.001) -> None: ...
    def query(self, step_length: float, step_height: float, method: str = "barycentric",
              cursor: Optional[LibraryQueryCursor] = None) -> LibraryAnswer: ...
    def query_path(self, points: FloatArray, method: str = "barycentric") -> Tuple[FloatArray, FloatArray,
                                                                                     npt.NDArray[np.uint32]]:
        """(values (k, d), hull_distance (k,), flags (k,) as QueryFlag bits)."""
    def find_site(self, id: int) -> int: ...
    def hull(self) -> List[int]: ...
    def edges(self) -> IntArray: ...
    def triangles(self) -> IntArray: ...
    @property
    def dimension(self) -> int: ...
    @property
    def site_count(self) -> int: ...
    @property
    def site_ids(self) -> IntArray: ...
    @property
    def sites(self) -> FloatArray: ...
    @property
    def site_values(self) -> FloatArray: ...
    @property
    def shape(self) -> str: ...
    @property
    def merges(self) -> List[Dict[str, Any]]: ...
    @property
    def normalization(self) -> Dict[str, Any]: ...


# --- Footsteps and the walk along a path -----------------------------------------------------------

class GroundSurface:
    """The ground from the scene: a triangle mesh cast into from above (uniform grid over x, y)."""

    triangle_count: int
    skipped_triangles: int
    bounds: Tuple[float, float, float, float]
    def cast(self, x: float, y: float, top: float = ...) -> Optional[Tuple[float, List[float], int]]:
        """(z, normal, triangle index) of the highest surface point under (x, y) at or below top, or None."""
    def heights(self, xy: FloatArray, tops: Optional[FloatArray] = None) -> FloatArray:
        """Highest surface height under each (x, y) row of an (N, 2) array at or below tops (one per row);
        NaN where there is none."""


def ground_from_mesh(vertices: FloatArray, triangles: IntArray, source: str = "ground") -> GroundSurface: ...
def ground_from_height_field(x0: float, y0: float, cell_m: float, heights: FloatArray,
                             source: str = "ground") -> GroundSurface:
    """heights[i][j] is the ground at (x0 + j * cell_m, y0 + i * cell_m)."""


GROUND_MAX_PITCH_DEG: float
DEFAULT_SMOOTHING_S: float
MAX_SMOOTHING_S: float
GROUND_CLEARANCE_LEGS: float  # The swing's clearance over the ground from the scene, in leg lengths.
GROUND_REACH_LEGS: float  # Geometry higher than this above where the foot stands is overhead, leg lengths.
MAX_HOLD_FRAMES: int  # The longest hold of the standing pose at either end of a path walk, frames.


def plan_footsteps(clip: Clip, points: FloatArray, segments: FloatArray,
                   library: Optional[GaitLibraryIndex] = None, clamp: bool = False, preset: str = "auto",
                   max_turn_deg: float = 40.0, source: str = "path", start: str = "standing",
                   end: str = "standing", ground: Optional[GroundSurface] = None) -> Dict[str, Any]:
    """Footprints along a path; segments rows are start_m, step_length_m, step_height_m, rise_m;
    max_turn_deg: largest heading change from one footprint to the next (10-90); start and end are
    "standing" or "mid-stride"; ground: the surface the footprints are cast onto."""
def walk_path(clip: Clip, points: FloatArray, segments: FloatArray, library: Optional[GaitLibraryIndex] = None,
              fps: float = 30.0, step_seconds: float = 0.0, clamp: bool = False, preset: str = "auto",
              max_turn_deg: float = 40.0, source: str = "path", start: str = "standing", end: str = "standing",
              hold_start: int = 0, hold_end: int = 0, ground: Optional[GroundSurface] = None,
              smoothing_s: float = 0.05) -> Dict[str, Any]:
    """The walk along a path: the plan's dict plus clip, swings, steps, frame_count, fps, smoothing_s, ...;
    hold_start and hold_end frames of the standing pose before and after the walk; smoothing_s the Gaussian
    (seconds) the body and swings are smoothed with over time. Each step has library_side (inside, longer,
    higher, shorter, lower: where the gait it takes from the library lies against the library's walks; a
    shortened step takes its segment's gait), outside_library and shortened (shorter than its segments'
    full steps: into or out of standing, or turning)."""


# --- Blender pose-bone bases ----------------------------------------------------------------------

def bone_basis(rotations: FloatArray, to_bone: FloatArray, modes: List[str]) -> npt.NDArray[np.float32]:
    """(frames, joints, 4) float32 basis rotations: quaternions, or Euler x, y, z (4th value 0)."""
