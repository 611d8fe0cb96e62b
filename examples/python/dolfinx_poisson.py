#!/usr/bin/env python3
"""Anisotropic adaptation of a DOLFINx 0.5 Poisson solution with the anisometric module.

The PDE is the program's case `interior_layer`: -Laplace u = f on [-1,1]^2 with the exact
solution u = tanh((2x - sin 5y)/delta), delta = 0.1, and u on the boundary. For each target
number of triangles N, every pass solves with DOLFINx (P1 or P2 Lagrange, LU), recovers the
metric from u_h with anisometric (values at the P1/P2 nodes -> least-squares derivatives ->
the optimal H1 metric of the thesis, scaled to N), remeshes with anisometric.adapt and solves
again. Each pass prints the true errors ||u - u_h||_L2 and |u - u_h|_H1 (DOLFINx quadrature of
the exact solution) next to a uniform mesh of the same size; the end prints the least-squares
slopes of log(error) against log(N) next to the optimal ones (L2 -(k+1)/2, H1 -k/2), as
`anisometric study --case interior_layer --norm H1 --degree k --optimize off` does.

  PYTHONPATH=build/python /usr/bin/python3 examples/python/dolfinx_poisson.py [--degree 1|2]
      [--targets N1,N2,...] [--passes 4] [--ci]

Exit status: 0 when the adapted mesh beats the uniform one at every N (and, without --ci, the
H1 slope is within 0.15 of optimal); 1 otherwise; 77 (skipped) when DOLFINx is not installed.
"""
import argparse
import logging
import sys

import numpy as np

try:
    import dolfinx
    import dolfinx.fem.petsc
    import ufl
    from mpi4py import MPI
    from scipy.spatial import cKDTree
except ImportError as error:  # CTest: SKIP_RETURN_CODE 77
    print(f"skipped: DOLFINx 0.5 (python3-dolfinx) is not available: {error}")
    sys.exit(77)

import anisometric as am

logging.getLogger().setLevel(logging.WARNING)  # FFCx reports every JIT compilation at INFO

DELTA = 0.1
AREA = 4.0  # |[-1,1]^2|


def exact(x, y):
    return np.tanh((2 * x - np.sin(5 * y)) / DELTA)


def to_dolfinx(mesh):
    cell = ufl.Mesh(ufl.VectorElement("Lagrange", ufl.triangle, 1))
    return dolfinx.mesh.create_mesh(MPI.COMM_SELF, mesh.triangles.astype(np.int64), np.array(mesh.points), cell)


def solve(mesh, degree):
    """u_h on `mesh` and its true errors (L2, H1 semi-norm) against the exact solution."""
    msh = to_dolfinx(mesh)
    V = dolfinx.fem.FunctionSpace(msh, ("Lagrange", degree))
    X = ufl.SpatialCoordinate(msh)
    u_exact = ufl.tanh((2 * X[0] - ufl.sin(5 * X[1])) / DELTA)
    f = -ufl.div(ufl.grad(u_exact))
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    a = ufl.inner(ufl.grad(u), ufl.grad(v)) * ufl.dx
    L = f * v * ufl.dx(metadata={"quadrature_degree": 2 * degree + 6})
    msh.topology.create_connectivity(1, 2)
    boundary = dolfinx.fem.locate_dofs_topological(V, 1, dolfinx.mesh.exterior_facet_indices(msh.topology))
    g = dolfinx.fem.Function(V)
    g.interpolate(lambda p: exact(p[0], p[1]))
    problem = dolfinx.fem.petsc.LinearProblem(a, L, bcs=[dolfinx.fem.dirichletbc(g, boundary)],
                                              petsc_options={"ksp_type": "preonly", "pc_type": "lu"})
    uh = problem.solve()
    return V, uh, errors(uh, u_exact)


def errors(uh, u_exact):
    e = uh - u_exact
    dx = ufl.dx(metadata={"quadrature_degree": 14})
    l2 = dolfinx.fem.assemble_scalar(dolfinx.fem.form(e * e * dx))
    h1 = dolfinx.fem.assemble_scalar(dolfinx.fem.form(ufl.inner(ufl.grad(e), ufl.grad(e)) * dx))
    return np.sqrt(l2), np.sqrt(h1)


def nodal_values(mesh, V, uh, degree):
    """u_h at anisometric's P1 nodes (vertices) or P2 nodes (vertices, then mesh.edges midpoints)."""
    nodes = mesh.points if degree == 1 else np.concatenate([mesh.points, mesh.points[mesh.edges].mean(axis=1)])
    distance, dof = cKDTree(V.tabulate_dof_coordinates()[:, :2]).query(nodes)
    assert distance.max() < 1e-10, "DOLFINx dofs are not at the Lagrange nodes"
    return uh.x.array[dof]


def uniform(n_triangles):
    n = max(1, round(np.sqrt(n_triangles / 2)))  # 2 n^2 triangles, as the program's uniform meshes
    return am.Mesh.rectangle(-1, 1, -1, 1, n, n)


def adapt_to(target, degree, passes, log):
    """The adaptation loop; returns the rows (pass, triangles, L2, H1) of the adapted meshes."""
    # the settings of `anisometric study`: anisotropy limit 10 for P1 (none for P2), largest
    # edge 10 sqrt(|domain| / N); grading/lipschitz: metric_field's (the program's) defaults
    d = am.program_defaults
    options = dict(norm="H1", degree=degree, a_max=d["study_a_max_p1"] if degree == 1 else 0,
                   h_max=d["study_hmax_factor"] * np.sqrt(AREA / target))
    mesh, correction, rows = uniform(target), 1.0, []
    V, uh, _ = solve(mesh, degree)
    for k in range(1, passes + 1):
        values = nodal_values(mesh, V, uh, degree)
        for attempt in range(4):  # the last pass retries to meet N within the study's 5%
            request = target / correction
            metric = am.metric_field(mesh, values=values, data=f"P{degree}", target=request, **options)
            new = am.adapt(mesh, metric)
            correction = new.num_triangles / request
            if k < passes or abs(new.num_triangles / target - 1) <= d["study_tolerance"]:
                break
        mesh = new
        V, uh, (l2, h1) = solve(mesh, degree)  # the errors of this pass, and the next pass' data
        um = uniform(mesh.num_triangles)
        _, _, (ul2, uh1) = solve(um, degree)
        rows.append((k, mesh.num_triangles, l2, h1, um.num_triangles, ul2, uh1))
        log(f"  N {target:>6} pass {k}: {mesh.num_triangles:>6} triangles  L2 {l2:.3e}  H1 {h1:.3e}   "
            f"uniform {um.num_triangles:>6}: L2 {ul2:.3e}  H1 {uh1:.3e}")
    return rows


def slope(n, e):
    return np.polyfit(np.log(n), np.log(e), 1)[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--degree", type=int, choices=[1, 2], action="append")
    parser.add_argument("--targets", help="comma-separated triangle counts (default: P1 2000..16000, P2 4000..32000, "
                        "where the H1 slopes have left the pre-asymptotic range)")
    parser.add_argument("--passes", type=int, default=4)
    parser.add_argument("--ci", action="store_true", help="small sizes (targets 400,800,1600), no slope check")
    args = parser.parse_args()
    ok = True
    for degree in args.degree or [1, 2]:
        if args.ci:
            targets = [400, 800, 1600]
        elif args.targets:
            targets = [int(t) for t in args.targets.split(",")]
        else:
            targets = [2000, 4000, 8000, 16000] if degree == 1 else [4000, 8000, 16000, 32000]
        print(f"DOLFINx {dolfinx.__version__} P{degree}, interior_layer (delta {DELTA}), H1 metric, {args.passes} passes")
        final = [adapt_to(t, degree, args.passes, print)[-1] for t in targets]
        n = [r[1] for r in final]
        print(f"  P{degree} final passes:   N      adapted L2   H1        uniform L2   H1      (uniform/adapted H1)")
        for t, (_, nt, l2, h1, un, ul2, uh1) in zip(targets, final):
            print(f"  {t:>16} {nt:>6}  {l2:.3e}  {h1:.3e}    {ul2:.3e}  {uh1:.3e}   x{uh1 / h1:.2f}")
            ok &= h1 < uh1
        s = {name: slope(n, [r[i] for r in final]) for name, i in (("L2", 2), ("H1", 3), ("uL2", 5), ("uH1", 6))}
        print(f"  slopes: adapted L2 {s['L2']:+.3f} H1 {s['H1']:+.3f}   uniform L2 {s['uL2']:+.3f} H1 {s['uH1']:+.3f}   "
              f"(optimal L2 {-(degree + 1) / 2:+.2f}, H1 {-degree / 2:+.2f})")
        if not args.ci:
            ok &= abs(s["H1"] + degree / 2) <= 0.15
    print("OK" if ok else "FAILED: the adapted mesh does not beat the uniform one, or the H1 slope is not optimal")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
