"""anisometric: optimal anisotropic metrics and remeshing on numpy arrays.

The numerics are the C++ library's (the `anisometric` program's); see python/README.md.
"""
import numpy as _np

from . import _anisometric
from ._anisometric import (  # noqa: F401
    Mesh,
    average,
    complexity,
    enforce_spd,
    interpolate,
    interpolation_errors,
    intersect,
    program_defaults,
    quality,
    recover_derivatives,
    shape_matrix,
)

__all__ = [
    "Mesh", "Metric", "adapt", "average", "complexity", "enforce_spd", "interpolate", "interpolation_errors",
    "intersect", "metric_field", "program_defaults", "quality", "recover_derivatives", "shape_matrix",
]


class Metric(_np.ndarray):
    """An (N, 3) float64 array (m11, m12, m22 per vertex) returned by metric_field, which also
    remembers the remeshing options the program uses with it (remesh_options: gradation and
    smoothing 0 for a Lipschitz-bounded metric); numpy operations on it give plain arrays."""

    remesh_options = {}

    def __array_finalize__(self, obj):
        self.remesh_options = {}

    def __array_wrap__(self, out, context=None, return_scalar=False):
        return _np.asarray(out)


def metric_field(mesh, **options):
    """The optimal metric at the vertices, (N, 3) = m11, m12, m22, as `anisometric adapt`
    builds it: values= (P1 values (N,), or with data="P2" the P2 nodes (N + E,)) or
    derivatives= ((N, degree + 2)); norm="L2"|"Lp"|"H1"|"W1p", p=, degree=1|2, target= (alias
    target_complexity: triangles), h_min=, h_max=, a_max=, grading=, lipschitz= (defaults: the
    program's). Raises ValueError naming the bad option, shape or vertex."""
    array, remesh = _anisometric.metric_field(mesh, **options)
    metric = array.view(Metric)
    metric.remesh_options = dict(remesh)
    return metric


def adapt(mesh, metric, **options):
    """A new mesh of the domain of `mesh` (its boundary) whose edges have unit length in
    `metric` ((N, 3) at the vertices of `mesh`): remesher="gmsh" (BAMG in gmsh, with the
    program's fix for gmsh < 4.9) or "ffbamg", gradation=, smoothing=, verbosity=. A metric
    from metric_field brings the program's remeshing defaults (metric.remesh_options)."""
    merged = dict(getattr(metric, "remesh_options", {}))
    merged.update(options)
    return _anisometric.adapt(mesh, _np.asarray(metric), **merged)


def _from_meshio(m):
    """Mesh from a meshio.Mesh: its 'triangle' cells (or the corners of 'triangle6'), the x and
    y of the points they use (in their order), and the scalar point_data of those points."""
    import numpy as np

    blocks = [c.data[:, :3] for c in m.cells if c.type in ("triangle", "triangle6")]
    if not blocks:
        raise ValueError("from_meshio: the mesh has no 'triangle' cells")
    points = np.asarray(m.points, dtype=float)
    if points.ndim != 2 or points.shape[1] < 2:
        raise ValueError(f"from_meshio: points must have shape (N, 2) or (N, 3), got {points.shape}")
    triangles = np.concatenate(blocks)
    # points no triangle uses (gmsh's geometry points, ...) are dropped, as the program's reader does
    used, triangles = np.unique(triangles, return_inverse=True)
    mesh = Mesh(np.ascontiguousarray(points[used, :2]), triangles.reshape(-1, 3))
    mesh.point_data = {k: np.asarray(v, dtype=float)[used] for k, v in m.point_data.items()
                       if np.ndim(v) == 1}
    return mesh


def _to_meshio(self):
    """meshio.Mesh with 3-D points (z = 0), 'triangle' cells and the point_data."""
    import meshio
    import numpy as np

    points = np.zeros((self.num_vertices, 3))
    points[:, :2] = self.points
    return meshio.Mesh(points, [("triangle", np.array(self.triangles))],
                       point_data=dict(self.point_data))


Mesh.from_meshio = staticmethod(_from_meshio)
Mesh.to_meshio = _to_meshio
