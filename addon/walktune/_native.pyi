"""Type stub of the compiled core walktune._native (BVH, skeleton and gait areas).

Import it as ``from walktune.native import _native``, which checks the Python version first.
Arrays are numpy float64; quaternions are (w, x, y, z); the core works in metres, Z up.
"""

import os
from typing import Any, Dict, List, Optional, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

PathLike = Union[str, "os.PathLike[str]"]
FloatArray = npt.NDArray[np.float64]

PYTHON_VERSION: str
__version__: str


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
def analyze_gait(clip: Clip, preset: str = "auto", first_frame: int = -1, contact_speed_mps: float = 0.25,
                 contact_height_m: float = 0.06, min_contact_seconds: float = 0.06) -> Gait: ...
