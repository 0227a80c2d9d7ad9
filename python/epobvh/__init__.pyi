# Type stubs of the compiled module epobvh._epobvh (python/src), for editors and type checkers.
from typing import Any, overload

import numpy as np
import numpy.typing as npt

from . import experiment as experiment

class Scene:
    """Triangles (float32), with what loading them found."""

    def __init__(
        self,
        vertices: npt.ArrayLike,
        indices: npt.ArrayLike | None = None,
        *,
        keep_degenerate: bool = False,
        name: str = "<array>",
    ) -> None:
        """From vertices (n, 3) and indices (m, 3), or from a triangle array (m, 3, 3)."""
    @property
    def name(self) -> str: ...
    def __len__(self) -> int: ...
    @property
    def triangles(self) -> npt.NDArray[np.float32]:
        """A read-only (m, 3, 3) view."""
    @property
    def warnings(self) -> list[str]: ...
    @property
    def dropped(self) -> int: ...
    @property
    def surface_area(self) -> float: ...
    @property
    def bounds(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]: ...
    @property
    def fingerprint(self) -> int: ...
    def save(self, path: str) -> None:
        """Writes .ply or .obj, which load_scene reads back to the same triangles."""

def load_scene(spec: str, *, keep_degenerate: bool = False) -> Scene: ...
def builtin_scene_kinds() -> list[str]: ...

class Tree:
    """A binary BVH (nodes in depth-first order, the root first), or with width 4 or 8 a BVH4 or
    BVH8 (wide_nodes) with its binary expansion as nodes and refs."""

    @property
    def builder(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def scene_fingerprint(self) -> int: ...
    @property
    def triangle_count(self) -> int: ...
    def __len__(self) -> int: ...
    @property
    def nodes(self) -> np.ndarray:
        """Read-only view, dtype lo (3 f4), hi (3 f4), index u4, count u4 (count 0: inner)."""
    @property
    def refs(self) -> npt.NDArray[np.uint32]: ...
    @property
    def width(self) -> int:
        """2 for a binary tree, 4 or 8 for a wide one."""
    @property
    def wide_nodes(self) -> np.ndarray | None:
        """Read-only view, dtype lo (3, 8 f4), hi (3, 8 f4), child (8 u4), count (8 u4): per node
        the slots' boxes (axis, slot), then an inner child's node index (count 0) or a leaf's
        first reference (count > 0); unused slots (all past the width) have child 0xffffffff and
        count 0. None for a binary tree."""
    @property
    def wide_refs(self) -> npt.NDArray[np.uint32] | None: ...
    @property
    def wide_bounds(self) -> tuple[tuple[float, float, float], tuple[float, float, float]] | None:
        """The root's box (lo, hi); None for a binary tree."""
    @property
    def topology_hash(self) -> int: ...
    def validate(self, scene: Scene) -> list[str]: ...
    def save(self, path: str) -> None: ...

def build(
    scene: Scene,
    builder: str,
    *,
    max_leaf: int = ...,
    min_leaf: int = ...,
    bins: int = ...,
    ct: float = ...,
    ci: float = ...,
    alpha: float = ...,
    spatial_splits: bool = ...,
    spatial_price: float = ...,
    spatial_overlap: float = ...,
    max_refs: float = ...,
    no_unsplit: bool = ...,
    final_treelet: int = ...,
    presplit_budget: float = ...,
    presplit_priority: str = ...,
    epo_weight: str = ...,
    epo_min_refs: int = ...,
    epo_max_refs: int = ...,
    lookahead_depth: int = ...,
    lookahead_candidates: int = ...,
    lookahead_cost: str = ...,
    lookahead_frontier: str = ...,
    opt_alpha: float = ...,
    opt_iterations: int = ...,
    opt_candidates: int = ...,
    opt_schedule: str = ...,
    opt_treelet: int = ...,
    width: int = ...,
    wide_max_leaf: int = ...,
    threads: int = ...,
    seed: int = ...,
) -> Tree:
    """Builds a tree; every key of build_options() is a keyword (ValueError as the CLI's)."""

def load_bvh(path: str, scene: Scene | None = None) -> Tree: ...
def builders() -> list[tuple[str, str]]: ...
def build_options() -> list[dict[str, str]]: ...
def sah(tree: Tree, *, ct: float = 1.2, ci: float = 1.0) -> float: ...
def tree_stats(tree: Tree, *, ct: float = 1.2, ci: float = 1.0) -> dict[str, Any]:
    """A wide tree's: sah, width, nodes, leaves, refs, mean_children, max_depth, leaf_sizes."""

def wide_epo(
    scene: Scene, tree: Tree, *, ct: float = 1.2, ci: float = 1.0, threads: int = 0
) -> dict[str, float]:
    """Exact EPO of a wide tree: epo, inner, leaves, surface_area (epo() is binary only)."""

class EpoResult:
    """Exact EPO and its terms; the per-node arrays are by node index."""

    @property
    def epo(self) -> float: ...
    @property
    def inner(self) -> float: ...
    @property
    def leaves(self) -> float: ...
    @property
    def surface_area(self) -> float: ...
    @property
    def by_depth(self) -> npt.NDArray[np.float64]:
        """(depths, 2): the inner and leaf terms at each depth."""
    @property
    def node_area(self) -> npt.NDArray[np.float64]: ...
    @property
    def node_cost(self) -> npt.NDArray[np.float64]: ...
    @property
    def contribution(self) -> npt.NDArray[np.float64]: ...
    def __float__(self) -> float: ...

def epo(scene: Scene, tree: Tree, *, ct: float = 1.2, ci: float = 1.0, threads: int = 0) -> EpoResult: ...

class TraceResult:
    """Per-ray counts and hits of one traced ray set."""

    @property
    def kind(self) -> str: ...
    def __len__(self) -> int: ...
    @property
    def inner(self) -> npt.NDArray[np.uint32]: ...
    @property
    def leaves(self) -> npt.NDArray[np.uint32]: ...
    @property
    def tris(self) -> npt.NDArray[np.uint32]: ...
    @property
    def t(self) -> npt.NDArray[np.float32]: ...
    @property
    def triangle(self) -> npt.NDArray[np.uint32]:
        """The hit triangle, 2**32 - 1 for a miss."""
    @property
    def hit(self) -> npt.NDArray[np.bool_]: ...
    @property
    def cost(self) -> npt.NDArray[np.float32]:
        """ct * inner + ci * tris."""
    @property
    def seconds(self) -> float: ...

@overload
def trace(
    scene: Scene, tree: Tree, rays: str, *, seed: int = 1, camera: str = "", ct: float = 1.2,
    ci: float = 1.0, threads: int = 0,
) -> list[TraceResult]: ...
@overload
def trace(
    scene: Scene, tree: Tree, rays: npt.ArrayLike | None = None, *,
    org: npt.ArrayLike | None = None, dir: npt.ArrayLike | None = None,
    tmin: float = 0.0, tmax: float = ..., any_hit: bool = False,
    ct: float = 1.2, ci: float = 1.0, threads: int = 0,
) -> TraceResult: ...
def generate_rays(scene: Scene, spec: str, *, seed: int = 1, camera: str = "") -> list[tuple[str, npt.NDArray[np.float32]]]: ...
def load_rays(path: str) -> list[tuple[str, npt.NDArray[np.float32]]]: ...

class Correlation:
    @property
    def pearson(self) -> float: ...
    @property
    def spearman(self) -> float: ...

class ModelFit:
    """One model: m = k p, or m = c0 + k p, with p = (1 - alpha) SAH + alpha EPO (docs/fit.md)."""

    intercept: bool
    parameters: int
    alpha: float
    k: float
    c0: float
    alpha_se: float
    k_se: float
    c0_se: float
    alpha_at_bound: bool
    k_at_bound: bool
    ssr: float
    sigma: float
    r2: float
    adjusted_r2: float
    aicc: float
    bic: float
    predictor: Correlation
    loo_rmse: float
    loo_mean_relative_error: float

class FitResult:
    rows: int
    sah: Correlation
    epo: Correlation
    proportional: ModelFit
    @property
    def intercept(self) -> ModelFit | None: ...
    delta_aicc: float
    intercept_preferred: bool
    preference: str

def fit(
    sah: npt.ArrayLike,
    epo: npt.ArrayLike,
    m: npt.ArrayLike,
    weight: npt.ArrayLike | None = None,
    *,
    loss: str = "none",
    loss_scale: float = 0.0,
    intercept: bool = True,
    leave_one_out: bool = True,
) -> FitResult:
    """Fits alpha to columns of SAH, EPO and measured cost per ray (a DataFrame's columns too)."""
def fit_csv(
    path: str,
    scene: str,
    rays: str,
    *,
    loss: str = "none",
    loss_scale: float = 0.0,
    intercept: bool = True,
    leave_one_out: bool = True,
) -> FitResult:
    """Fits alpha to the rows of one scene and ray type of a results CSV (`epobvh fit`)."""
