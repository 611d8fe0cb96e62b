"""Mesh construction, numpy views, and round trips through meshio and the program's readers."""
import numpy as np
import pytest

import anisometric as am

meshio = pytest.importorskip("meshio")


def test_points_and_triangles_are_views_of_the_mesh(square):
    p, t = square.points, square.triangles
    assert p.shape == (441, 2) and t.shape == (800, 3) and t.dtype == np.int32
    assert not p.flags.writeable and not p.flags.owndata  # no copy: a view kept alive by the mesh
    assert p.base is not None
    assert np.shares_memory(p, square.points)


def test_clockwise_triangles_are_reoriented():
    m = am.Mesh([[0, 0], [1, 0], [0, 1]], [[0, 2, 1]])
    a, b, c = m.points[m.triangles[0]]
    assert (b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0] > 0


def test_edges_number_the_p2_nodes(square):
    e = square.edges
    assert e.shape == (800 + 441 - 1, 2)  # Euler: E = T + V - 1 on a disc
    assert np.all(e[:, 0] < e[:, 1])


def same_mesh(a, b):
    """Same points and the same triangles (as vertex sets), up to vertex renumbering."""
    assert a.num_vertices == b.num_vertices and a.num_triangles == b.num_triangles
    key = {tuple(np.round(p, 12)): i for i, p in enumerate(a.points)}
    to_a = np.array([key[tuple(np.round(p, 12))] for p in b.points])
    ta = {tuple(sorted(t)) for t in a.triangles}
    tb = {tuple(sorted(to_a[t])) for t in b.triangles}
    assert ta == tb
    return to_a


def test_meshio_round_trip_in_memory(square):
    square.point_data = {"u": square.points[:, 0] ** 2}
    m = square.to_meshio()
    assert m.points.shape == (441, 3) and m.cells[0].type == "triangle"
    back = am.Mesh.from_meshio(m)
    np.testing.assert_array_equal(back.points, square.points)
    np.testing.assert_array_equal(back.triangles, square.triangles)
    np.testing.assert_array_equal(back.point_data["u"], square.point_data["u"])


def test_from_meshio_drops_unused_points():
    m = meshio.Mesh(np.array([[9.0, 9.0, 0], [0, 0, 0], [1, 0, 0], [0, 1, 0]]), [("vertex", np.array([[0]])),
                    ("triangle", np.array([[1, 2, 3]]))], point_data={"u": np.array([5.0, 1, 2, 3])})
    mesh = am.Mesh.from_meshio(m)
    np.testing.assert_array_equal(mesh.points, [[0, 0], [1, 0], [0, 1]])
    np.testing.assert_array_equal(mesh.triangles, [[0, 1, 2]])
    np.testing.assert_array_equal(mesh.point_data["u"], [1, 2, 3])


@pytest.mark.parametrize("ext", [".msh", ".vtu", ".mesh"])
def test_files_written_by_meshio_are_read_by_the_program_reader(square, tmp_path, ext):
    m = square.to_meshio()
    if ext != ".mesh":  # medit files hold no nodal fields
        m.point_data = {"u": np.sin(square.points[:, 1])}
    path = str(tmp_path / ("m" + ext))
    if ext == ".msh":
        meshio.write(path, m, file_format="gmsh22", binary=False)
    else:
        meshio.write(path, m)
    back = am.Mesh.read(path)
    to_square = same_mesh(square, back)
    if ext != ".mesh":
        np.testing.assert_allclose(back.point_data["u"], np.sin(square.points[to_square, 1]), rtol=0, atol=1e-12)


@pytest.mark.parametrize("ext", [".msh", ".vtu", ".mesh"])
def test_files_written_by_the_program_writer_are_read_by_meshio(square, tmp_path, ext):
    path = str(tmp_path / ("m" + ext))
    fields = {} if ext == ".mesh" else {"u": square.points[:, 0] + 2 * square.points[:, 1]}
    square.write(path, point_data=fields)
    m = am.Mesh.from_meshio(meshio.read(path))
    same_mesh(square, m)
    again = am.Mesh.read(path)  # and by the program's own reader
    to_square = same_mesh(square, again)
    if fields:
        np.testing.assert_allclose(again.point_data["u"], fields["u"][to_square], atol=1e-12)


def test_medit_file_refuses_fields(square, tmp_path):
    with pytest.raises(ValueError, match="medit"):
        square.write(str(tmp_path / "m.mesh"), point_data={"u": np.zeros(441)})


def test_unreadable_files_name_the_file(tmp_path):
    with pytest.raises(RuntimeError, match="nowhere.msh.*no such file"):
        am.Mesh.read(str(tmp_path / "nowhere.msh"))
    bad = tmp_path / "m.off"
    bad.write_text("OFF\n")
    with pytest.raises(RuntimeError, match="unknown format"):
        am.Mesh.read(str(bad))
