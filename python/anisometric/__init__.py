"""anisometric: optimal anisotropic metrics and remeshing on numpy arrays.

The numerics are the C++ library's (the `anisometric` program's); see python/README.md.
"""
from ._anisometric import (  # noqa: F401
    Mesh,
    adapt,
    average,
    complexity,
    enforce_spd,
    interpolate,
    interpolation_errors,
    intersect,
    metric_field,
    quality,
    recover_derivatives,
    shape_matrix,
)

__all__ = [
    "Mesh", "adapt", "average", "complexity", "enforce_spd", "interpolate", "interpolation_errors",
    "intersect", "metric_field", "quality", "recover_derivatives", "shape_matrix",
]


def _from_meshio(m):
    """Mesh from a meshio.Mesh: its 'triangle' cells (or the corners of 'triangle6'), points'
    x and y, and its scalar point_data."""
    import numpy as np

    blocks = [c.data[:, :3] for c in m.cells if c.type in ("triangle", "triangle6")]
    if not blocks:
        raise ValueError("from_meshio: the mesh has no 'triangle' cells")
    points = np.asarray(m.points, dtype=float)
    if points.ndim != 2 or points.shape[1] < 2:
        raise ValueError(f"from_meshio: points must have shape (N, 2) or (N, 3), got {points.shape}")
    mesh = Mesh(np.ascontiguousarray(points[:, :2]), np.concatenate(blocks))
    mesh.point_data = {k: np.asarray(v, dtype=float) for k, v in m.point_data.items()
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
