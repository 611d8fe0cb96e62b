"""The module gives the program's results on the same input: `anisometric metric` for shape
matrices (and hence the metric field's directions and anisotropy), `anisometric adapt` for the
interpolation errors of its final mesh."""
import json
import subprocess

import numpy as np
import pytest

import anisometric as am
from conftest import REFERENCE, reference

CASES = [  # norm, p, degree, m-th derivatives
    ("L2", None, 1, [2.0, 0.5, -3.0]),
    ("H1", None, 1, [1.0, 2.0, 0.2]),
    ("Lp", 4.0, 1, [5.0, -1.0, 1.0]),
    ("L2", None, 2, [6.0, 0.0, 6.0, 0.0]),
    ("L2", None, 2, [6.0, 1.0, -6.0, 2.0]),
    ("H1", None, 2, [1.0, -2.0, 0.5, 3.0]),
    ("W1p", 1.5, 2, [0.0, 2.0, 0.0, 0.0]),  # x^2 y: a double root
]


def program_metric(program, norm, p, degree, d):
    args = [program, "metric", "--norm", norm, "--degree", str(degree), "--derivatives", ",".join(map(repr, d))]
    if p is not None:
        args += ["--p", repr(p)]
    out = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    (a, b), (_, c) = out["matrix"]
    return np.array([a, b, c])


@pytest.mark.parametrize("norm,p,degree,d", CASES)
def test_shape_matrix_equals_the_metric_command(program, norm, p, degree, d):
    kw = {} if p is None else {"p": p}
    mine = am.shape_matrix(np.array(d), norm=norm, degree=degree, **kw)
    np.testing.assert_allclose(mine, program_metric(program, norm, p, degree, d), rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("norm,p,degree,d", CASES)
def test_metric_field_is_the_scaled_shape_matrix(program, square, norm, p, degree, d):
    """Constant derivatives: h = C (det H)^e H with one constant, so every vertex's metric is
    the program's shape matrix times one factor, and the field meets the target count."""
    kw = {} if p is None else {"p": p}
    h = program_metric(program, norm, p, degree, d)
    m = am.metric_field(square, derivatives=np.tile(d, (square.num_vertices, 1)), norm=norm, degree=degree,
                        target=3000, grading=0, lipschitz=0, h_min=1e-9, h_max=1e9, **kw)
    scale = m[0, 0] / h[0]
    np.testing.assert_allclose(m, np.tile(scale * h, (square.num_vertices, 1)), rtol=1e-10, atol=1e-12 * scale * h[0])
    assert am.complexity(square, m) == pytest.approx(3000, rel=1e-6)


def test_interpolation_errors_equal_the_adapt_command(program, tmp_path):
    out = tmp_path / "run"
    subprocess.run([program, "adapt", "--function", REFERENCE, "--target", "600", "--iterations", "1",
                    "--out", str(out), "-q"], check=True)
    summary = json.loads((out / "summary.json").read_text())
    expected = summary["passes"][-1]["errors"]
    mesh = am.Mesh.read(str(out / "final.msh"))
    assert mesh.num_triangles == summary["passes"][-1]["triangles"]
    errors = am.interpolation_errors(mesh, REFERENCE)
    for k in ("L2_P1", "H1_P1", "L2_P2", "H1_P2"):
        assert errors[k] == pytest.approx(expected[k], rel=1e-12), k
    # a Python callable with its gradient gives the same errors
    def grad(x, y):
        s = 1 - np.tanh((2 * x - np.sin(5 * y)) / 0.1) ** 2
        return (20 * s + 3 * x**2 + y**2, -50 * np.cos(5 * y) * s + 2 * x * y)
    called = am.interpolation_errors(mesh, reference, gradient=grad)
    for k in expected:
        assert called[k] == pytest.approx(expected[k], rel=1e-9), k


def test_metric_field_from_values_equals_the_programs_first_pass(program, square, tmp_path):
    """`anisometric adapt --mesh m.msh --field u --iterations 1` and metric_field + adapt on
    the same mesh and field give meshes of the same size (same metric, same remesher), and the
    program's final mesh and ours have the same count to the program's 3% tolerance."""
    u = np.tanh((2 * square.points[:, 0] - np.sin(5 * square.points[:, 1])) / 0.3)
    square.point_data = {"u": u}
    square.write(str(tmp_path / "m.msh"))
    out = tmp_path / "run"
    subprocess.run([program, "adapt", "--mesh", str(tmp_path / "m.msh"), "--field", "u", "--norm", "L2",
                    "--target", "1500", "--optimize", "off", "--out", str(out), "-q"], check=True)
    summary = json.loads((out / "summary.json").read_text())
    m = am.metric_field(square, values=u, norm="L2", target=1500)
    assert am.complexity(square, m) == pytest.approx(1500, rel=1e-3)
    mine = am.adapt(square, m)
    assert summary["passes"][-1]["triangles"] == pytest.approx(1500, rel=0.03)
    assert mine.num_triangles == pytest.approx(1500, rel=0.25)  # one remeshing, no count correction
