"""Type stubs of mlsslice (the native module mlsslice._mlsslice)."""

import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
#: Every keyword `slice` takes (the flags of `mlsslice slice` with `_` for `-`).
OPTIONS: List[str]

PathLike = Union[str, "os.PathLike[str]"]
ArrayLike = npt.ArrayLike

class Error(ValueError):
    """A bad setting, bad points or an unusable input."""

    #: The keyword argument the error is about ("cusp", "points", "infill"), or None.
    field: Optional[str]

class SliceWarning(UserWarning):
    """What the binary prints as `warning:` lines (a part size that says the unit is wrong,
    layers over the cusp bound, open contours that cannot be contained)."""

class Cloud:
    """A point cloud read by `read`."""

    #: The positions, (N, 3) float64, input units.
    points: npt.NDArray[np.float64]
    #: The normals, (N, 3) float64, or None when the file has none.
    normals: Optional[npt.NDArray[np.float64]]
    def __len__(self) -> int: ...

class Contour:
    """One closed loop or open polyline of a layer."""

    #: (M, 3) float64, input units, on the slice plane; a loop does not repeat its first point.
    points: npt.NDArray[np.float64]
    #: Whether the last point connects to the first.
    closed: bool
    #: Whether the loop bounds a hole (clockwise seen from +axis).
    hole: bool
    def __len__(self) -> int: ...

class Layer:
    """One layer: the slab from `bottom` to `top` along the axis (input units)."""

    index: int
    bottom: float
    top: float
    thickness: float
    #: The height of the plane the contours were cut at.
    slice_height: float
    #: Outer loops before their holes.
    contours: List[Contour]

class Slices:
    """The result of `slice`."""

    #: The layers, bottom to top (a new list on each access).
    layers: List[Layer]
    #: The JSON document's "stats" object as a dict.
    stats: Dict[str, Any]
    #: "contours", "fdm" or "slm".
    process: str
    #: fdm/slm: per layer, role ("skirt", "wall_outer", "wall_inner", "open_line", "skin",
    #: "fill", "contour", "hatch") -> list of (K, 2) float64 arrays of (u, v) in mm.
    #: None for contours.
    toolpaths: Optional[List[Dict[str, List[npt.NDArray[np.float64]]]]]
    #: fdm/slm: (bottom, top) in mm of each toolpath layer (the G-code's Z). None for contours.
    toolpath_heights: Optional[List[Tuple[float, float]]]
    def write(self, path: PathLike, format: Optional[str] = None) -> None:
        """Write `path` atomically (format: json, cli, cli-binary, svg, gcode; None: from the extension)."""
    def to_json(self) -> str:
        """The binary's JSON document (contours only)."""
    def to_bytes(self, format: str) -> bytes:
        """The bytes `write` would write in `format`."""
    def summary(self, format: str, path: PathLike) -> str:
        """The summary the binary prints after writing `path`."""
    def __len__(self) -> int: ...

def read(path: PathLike) -> Cloud:
    """Read a PLY, XYZ/TXT/CSV, PCD, OBJ or Stanford .conf file, or "synth:SHAPE[:N]"."""

def slice(
    points: Union[ArrayLike, Cloud],
    normals: Optional[ArrayLike] = None,
    *,
    axis: Union[Sequence[float], str, None] = None,
    cusp: Optional[float] = None,
    chord: Optional[float] = None,
    units_mm: Optional[float] = None,
    process: Optional[str] = None,
    progress: Optional[Callable[[str, int, int], Any]] = None,
    # the layers (input units)
    layer_min: Optional[float] = ...,
    layer_max: Optional[float] = ...,
    uniform: Optional[float] = ...,
    containment: Optional[str] = ...,
    threads: Optional[int] = ...,
    close_gaps: Optional[float] = ...,
    r_max: Optional[float] = ...,
    hole_weight: Optional[float] = ...,
    data_edge: Union[bool, str, None] = ...,
    restack: Union[bool, str, None] = ...,
    method: Optional[str] = ...,
    band: Optional[float] = ...,
    # the input
    outliers: Union[float, bool, None] = ...,
    outlier_neighbors: Optional[int] = ...,
    max_points: Optional[int] = ...,
    max_memory: Union[int, str, None] = ...,
    # the surface
    surface: Optional[str] = ...,
    h: Union[float, str, None] = ...,
    h_factor: Optional[float] = ...,
    cutoff: Optional[float] = ...,
    recompute_normals: Optional[bool] = ...,
    normal_neighbors: Optional[int] = ...,
    normal_smoothing: Union[int, str, None] = ...,
    curvature: Optional[str] = ...,
    # the machine (mm, degrees C, mm/s, degrees)
    perimeters: Optional[int] = ...,
    skirt_loops: Optional[int] = ...,
    seam: Optional[str] = ...,
    bed_size: Union[Sequence[float], str, None] = ...,
    start_gcode: Optional[PathLike] = ...,
    end_gcode: Optional[PathLike] = ...,
    config: Optional[PathLike] = ...,
    nozzle: Optional[float] = ...,
    line_width: Optional[float] = ...,
    infill: Optional[float] = ...,
    infill_angle: Optional[float] = ...,
    top_thickness: Optional[float] = ...,
    bottom_thickness: Optional[float] = ...,
    first_layer_height: Optional[float] = ...,
    z_step: Optional[float] = ...,
    layer_step: Optional[float] = ...,
    filament: Optional[float] = ...,
    temperature: Optional[float] = ...,
    bed_temperature: Optional[float] = ...,
    print_speed: Optional[float] = ...,
    first_layer_speed: Optional[float] = ...,
    travel_speed: Optional[float] = ...,
    retract: Optional[float] = ...,
    retract_speed: Optional[float] = ...,
    beam_offset: Optional[float] = ...,
    hatch_spacing: Optional[float] = ...,
    hatch_angle: Optional[float] = ...,
    hatch_rotation: Optional[float] = ...,
    hatch_stripes: Optional[float] = ...,
    resolution: Optional[float] = ...,
    skirt_distance: Optional[float] = ...,
    brim_width: Optional[float] = ...,
    acceleration: Optional[float] = ...,
    infill_overlap: Optional[float] = ...,
) -> Slices:
    """Slice points through their MLS surface as `mlsslice slice` does."""
