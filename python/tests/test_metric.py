"""Facts about the bound core functions: exactness of recovery and transfer, the metric
algebra's order properties, quality, remeshing along a rotated metric, the GIL released."""
import threading
import time

import numpy as np
import pytest

import anisometric as am


def test_recovery_is_exact_on_polynomials(square):
    x, y = square.points.T
    d2 = am.recover_derivatives(square, 3 * x**2 - 2 * x * y + y**2 + x, 2)
    np.testing.assert_allclose(d2, np.tile([6, -2, 2], (441, 1)), atol=1e-8)
    # P2 data: vertices, then edge midpoints in mesh.edges order
    mid = square.points[square.edges].mean(axis=1)
    nodes = np.concatenate([square.points, mid])
    f = nodes[:, 0] ** 3 + 3 * nodes[:, 0] * nodes[:, 1] ** 2
    d3 = am.recover_derivatives(square, f, 3, data="P2")
    np.testing.assert_allclose(d3, np.tile([6, 0, 6, 0], (441, 1)), atol=1e-6)


def test_metric_field_meets_the_target_and_is_spd(square):
    u = np.tanh((2 * square.points[:, 0] - np.sin(5 * square.points[:, 1])) / 0.2)
    for norm, degree in [("L2", 1), ("H1", 1), ("L2", 2), ("H1", 2)]:
        m = am.metric_field(square, values=u, norm=norm, degree=degree, target_complexity=2500)
        assert m.shape == (441, 3) and m.flags.c_contiguous
        assert np.all(m[:, 0] * m[:, 2] - m[:, 1] ** 2 > 0)
        assert am.complexity(square, m) == pytest.approx(2500, rel=1e-3)
        h_max = 2.0  # the default: the domain's size
        assert np.all(np.linalg.eigvalsh(np.stack([m[:, [0, 1]], m[:, [1, 2]]], 1)) >= (1 - 1e-9) / h_max**2)


def test_anisotropy_limit(square):
    u = np.tanh(square.points[:, 0] / 0.05)
    m = am.metric_field(square, values=u, norm="H1", a_max=5, grading=0, lipschitz=0)
    ev = np.linalg.eigvalsh(np.stack([m[:, [0, 1]], m[:, [1, 2]]], 1))
    assert np.max(ev[:, 1] / ev[:, 0]) <= 25 * (1 + 1e-9)


def spd(m):
    return np.stack([m[:, [0, 1]], m[:, [1, 2]]], 1)


def test_intersection_dominates_both_and_average_is_linear(square):
    rng = np.random.default_rng(1)
    def random_metrics(n):
        a = rng.normal(size=(n, 2, 2))
        h = a @ a.transpose(0, 2, 1) + 0.1 * np.eye(2)
        return np.c_[h[:, 0, 0], h[:, 0, 1], h[:, 1, 1]]
    m1, m2 = random_metrics(441), random_metrics(441)
    i = am.intersect(m1, m2)
    for m in (m1, m2):
        assert np.all(np.linalg.eigvalsh(spd(i) - spd(m)) >= -1e-9 * np.abs(i).max())
    np.testing.assert_allclose(am.intersect(m1, m1), m1, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(am.average(m1, m2, weights=[1, 3]), 0.25 * m1 + 0.75 * m2, rtol=1e-14)


def test_enforce_spd_clamps_sizes_and_anisotropy(square):
    m = np.tile([1e8, 0.0, -1e-9], (441, 1))
    e = am.enforce_spd(square, m, h_min=0.01, h_max=1, a_max=10)
    np.testing.assert_allclose(e[0], [1e4, 0, 1e2], rtol=1e-12)


def test_quality_of_a_uniform_mesh(square):
    s, rho, sigma = am.quality(square)
    assert s == pytest.approx(1.0)  # right angles: tan(45 deg) = 1
    assert rho == pytest.approx(4.0)  # diam^2/|T| = 2h^2 / (h^2/2)
    assert sigma == pytest.approx(1.0)  # all triangles of the same size


def test_interpolate_reproduces_linear_functions(square):
    fine = am.Mesh.rectangle(-1, 1, -1, 1, 33, 27)
    lin = lambda p: np.c_[2 * p[:, 0] - p[:, 1] + 1, p[:, 1]]
    np.testing.assert_allclose(am.interpolate(lin(square.points), square, fine), lin(fine.points), atol=1e-12)
    assert am.interpolate(square.points[:, 0], square, fine).shape == (fine.num_vertices,)


def long_edge_angle(mesh):
    p = mesh.points[mesh.triangles]
    e = np.roll(p, -1, axis=1) - p
    k = np.argmax(np.hypot(e[..., 0], e[..., 1]), axis=1)
    v = e[np.arange(len(k)), k]
    a = np.arctan2(v[:, 1], v[:, 0])
    c, s = np.cos(2 * a).mean(), np.sin(2 * a).mean()
    return np.degrees(0.5 * np.arctan2(s, c)) % 180, np.hypot(c, s)


@pytest.mark.parametrize("remesher", ["gmsh", "ffbamg"])
def test_adapt_follows_a_rotated_constant_metric(remesher):
    """The gmsh < 4.9 rotated-metric fix works inside the Python module too: a constant metric
    with its large eigenvalue along 30 degrees gives long edges along 120 degrees."""
    import shutil
    if remesher == "ffbamg" and not shutil.which("ffbamg"):
        pytest.skip("ffbamg is not installed")
    th = np.pi / 6
    r = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    h = r @ np.diag([1e4, 25]) @ r.T
    n, low, high = (8, 0.8, 1.3) if remesher == "gmsh" else (16, 0.7, 1.4)  # as the program's remesher tests
    bg = am.Mesh.rectangle(0, 1, 0, 1, n, n)
    out = am.adapt(bg, np.tile([h[0, 0], h[0, 1], h[1, 1]], (bg.num_vertices, 1)), remesher=remesher)
    predicted = 4 / np.sqrt(3) * np.sqrt(np.linalg.det(h))
    assert low * predicted < out.num_triangles < high * predicted
    angle, concentration = long_edge_angle(out)
    assert angle == pytest.approx(120, abs=3.6) and concentration > 0.8


def test_long_calls_release_the_gil():
    mesh = am.Mesh.rectangle(-1, 1, -1, 1, 300, 300)
    u = np.tanh((2 * mesh.points[:, 0] - np.sin(5 * mesh.points[:, 1])) / 0.1)
    started, done = threading.Event(), threading.Event()
    def work():
        started.set()
        am.metric_field(mesh, values=u, norm="L2", degree=2, target=20000)
        done.set()
    t = threading.Thread(target=work)
    t0 = time.process_time()
    t.start()
    started.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    # with the GIL held for the whole call this loop could not run while the metric is built
    assert ticks >= 20, (ticks, time.process_time() - t0)
