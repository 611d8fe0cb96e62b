"""Bad input raises ValueError naming the shape, vertex or option; never a NaN metric."""
import numpy as np
import pytest

import anisometric as am


@pytest.mark.parametrize("points,triangles,message", [
    (np.zeros((3, 3)), [[0, 1, 2]], r"points must have shape \(N, 2\).*\(3, 3\)"),
    ([[0, 0], [1, 0], [0, 1]], [[0, 1]], r"triangles must have shape \(M, 3\).*\(1, 2\)"),
    ([[0, 0], [1, 0], [0, 1]], [[0, 1, 3]], r"triangle 0 refers to vertex 3"),
    ([[0, 0], [1, 0], [np.nan, 1]], [[0, 1, 2]], r"vertex 2 has a non-finite value"),
    ([[0, 0], [1, 0], [2, 0]], [[0, 1, 2]], r"triangle 0 has zero area"),
])
def test_bad_meshes(points, triangles, message):
    with pytest.raises(ValueError, match=message):
        am.Mesh(np.asarray(points, dtype=float), np.asarray(triangles))


def test_wrong_shapes_name_the_expected_shape(square):
    with pytest.raises(ValueError, match=r"values must have shape \(441,\) for 441 vertices, got \(440,\)"):
        am.metric_field(square, values=np.zeros(440))
    with pytest.raises(ValueError, match=r"derivatives .* must have shape \(441, 3\) .* got \(441, 4\)"):
        am.metric_field(square, derivatives=np.zeros((441, 4)), degree=1)
    with pytest.raises(ValueError, match=r"metric must have shape \(441, 3\) .* got \(441, 2\)"):
        am.adapt(square, np.ones((441, 2)))
    with pytest.raises(ValueError, match=r"P2: vertices then edge midpoints\) must have shape \(1681,\) for 1681 P2 nodes"):
        am.recover_derivatives(square, np.zeros(441), 2, data="P2")


def test_nan_values_name_the_vertex(square):
    u = square.points[:, 0] ** 2
    u[17] = np.nan
    with pytest.raises(ValueError, match="values: vertex 17 has a non-finite value"):
        am.metric_field(square, values=u)
    d = np.ones((441, 3))
    d[5, 1] = np.inf
    with pytest.raises(ValueError, match="derivatives: vertex 5"):
        am.metric_field(square, derivatives=d)


def test_non_spd_metrics_name_the_vertex(square):
    m = np.tile([1.0, 0.0, 1.0], (441, 1))
    m[12] = [1.0, 2.0, 1.0]  # eigenvalues 3 and -1
    for call in (lambda: am.adapt(square, m), lambda: am.complexity(square, m), lambda: am.quality(square, m),
                 lambda: am.intersect(m, m)):
        with pytest.raises(ValueError, match=r"vertex 12 is not SPD \(m11 = 1, m12 = 2, m22 = 1\)"):
            call()
    fixed = am.enforce_spd(square, m)  # |eigenvalues|: 3 and 1
    np.testing.assert_allclose(fixed[12], [2, 1, 2], rtol=1e-12)


@pytest.mark.parametrize("kwargs,message", [
    ({"nrom": "L2"}, r"metric_field: unknown option 'nrom' \(known: .*norm"),
    ({"norm": "L3"}, r"unknown norm 'L3'"),
    ({"norm": "H1", "p": 3}, r"norm H1 means p = 2; use norm W1p with p 3"),
    ({"degree": 4}, r"degree must be 1 \(P1\), 2 \(P2\) or 3 \(P3\), got 4"),
    ({"target": float("nan")}, r"option 'target' must be a finite number"),
    ({"target": "many"}, r"option 'target' must be a number, got 'many'"),
    ({"target": 100, "target_complexity": 200}, r"option 'target' given twice"),
    ({"h_min": 1, "h_max": 0.5}, r"need 0 < h_min < h_max \(got 1 and 0.5\)"),
    ({"target": 5}, r"target must be in \[10, 5e7\], got 5"),
    ({"h_max": -1}, r"h_max must be > 0"),
    ({"a_max": 0.5}, r"a_max must be 0 \(no anisotropy limit\) or in \[1, 1e6\]"),
    ({"grading": -1}, r"grading must be >= 0 \(0 = off\), got -1"),
    ({"lipschitz": -0.5}, r"lipschitz must be >= 0"),
    ({"data": "P3"}, r"data must be 'P1' or 'P2'"),
])
def test_bad_options_name_the_option(square, kwargs, message):
    with pytest.raises(ValueError, match=message):
        am.metric_field(square, values=square.points[:, 0] ** 2, **kwargs)


def test_other_functions_refuse_unknown_options(square):
    m = am.metric_field(square, values=square.points[:, 0] ** 2)
    with pytest.raises(ValueError, match=r"adapt: unknown remesher 'mmg'"):
        am.adapt(square, m, remesher="mmg")
    with pytest.raises(ValueError, match=r"adapt: unknown option 'hmax'"):
        am.adapt(square, m, hmax=1)
    with pytest.raises(ValueError, match=r"enforce_spd: unknown option 'hmin'"):
        am.enforce_spd(square, m, hmin=1)
    with pytest.raises(ValueError, match="position 2"):
        am.interpolation_errors(square, "x*$y")


def test_degenerate_data_gives_a_finite_metric(square):
    """Constant and linear data have no curvature: the coarsest allowed metric, never NaN."""
    for u in (np.zeros(441), square.points @ [2.0, -1.0]):
        m = am.metric_field(square, values=u, grading=0)
        assert np.all(np.isfinite(m))
        assert np.all(m[:, 0] > 0) and np.all(m[:, 0] * m[:, 2] - m[:, 1] ** 2 > 0)


def test_a_callable_returning_nan_is_an_error(square):
    with pytest.raises(ValueError, match="not finite"):
        am.interpolation_errors(square, lambda x, y: np.nan if x > 0.5 else x)
