"""Shared fixtures: small meshes and the path of the `anisometric` program (ANISOMETRIC_EXE,
set by CTest)."""
import os
import shutil

import numpy as np
import pytest

import anisometric as am

REFERENCE = "tanh((2*x - sin(5*y))/0.1) + x^3 + x*y^2"  # the thesis' reference function


def reference(x, y):
    return np.tanh((2 * x - np.sin(5 * y)) / 0.1) + x**3 + x * y**2


@pytest.fixture
def square():
    """[-1,1]^2, 20x20 squares cut in two: 441 vertices, 800 triangles."""
    return am.Mesh.rectangle(-1, 1, -1, 1, 20, 20)


@pytest.fixture
def program():
    exe = os.environ.get("ANISOMETRIC_EXE") or shutil.which("anisometric")
    if not exe or not os.path.exists(exe):
        pytest.skip("the anisometric program is not built (set ANISOMETRIC_EXE)")
    return exe
