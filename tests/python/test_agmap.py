# The Python module against the CLI: the same maps as `agmap bake --dump-values` on the shared
# meshes, the solver object against the one-shot call, curves with known answers, the GIL released
# during solves, and ValueError with the CLI's one-line messages.
import os
import threading

import numpy as np
import pytest

import agmap
from conftest import read_dump, read_obj, run_cli

# (mesh, sources, CLI flags, module keyword arguments). The 36K-vertex bunny runs the euclidean
# TS solver only: its curvature map takes the CLI and the module 10+ s each.
CASES = [
    ("woody.obj", [0], [], {}),
    ("woody.obj", [10, 600], ["--metric", "curvature-variation", "--B", "0.5"],
     {"metric": "curvature-variation", "B": 0.5}),
    ("fandisk.obj", [100], ["--metric", "euclidean"], {"metric": "euclidean"}),
    ("fandisk.obj", [5], ["--metric", "l1", "--frame-axis", "y"], {"metric": "l1", "frame_axis": "y"}),
    ("spot/spot.obj", [0], ["--anisotropy", "2"], {"anisotropy": 2}),
    ("stanford-bunny.obj", [0], ["--metric", "euclidean", "--solver", "ts"], {"metric": "euclidean", "solver": "ts"}),
]


@pytest.mark.parametrize("mesh,sources,flags,kwargs", CASES, ids=[f"{c[0]}:{' '.join(c[2]) or 'default'}" for c in CASES])
def test_distance_equals_cli_dump_values(tmp_path, agmap_binary, meshes_dir, mesh, sources, flags, kwargs):
    path = os.path.join(meshes_dir, mesh)
    args = ["bake", path, "-o", str(tmp_path / "out.glb"), "--dump-values", str(tmp_path / "u.txt"), "--quiet"]
    for s in sources:
        args += ["--source-vertex", str(s)]
    r = run_cli(agmap_binary, args + flags)
    assert r.returncode == 0, r.stderr
    cli = read_dump(tmp_path / "u.txt")
    V, F = read_obj(path)
    u = agmap.distance(V, F, sources, **kwargs)
    assert isinstance(u, np.ndarray) and u.dtype == np.float64 and u.shape == (len(V),)
    # The same stages on the same welded surface: equal up to the CLI's %.9g rounding (at most 5e-9
    # of a value).
    np.testing.assert_allclose(u, cli, rtol=6e-9, atol=0)
    assert np.all(u[sources] == 0)


def test_solver_keeps_its_precomputation_for_many_source_sets(meshes_dir):
    V, F = read_obj(os.path.join(meshes_dir, "woody.obj"))
    solver = agmap.Solver(V, F, metric="curvature")
    assert solver.rows == len(V)
    for sources in ([0], [3, 400], np.array([693], dtype=np.int32)):
        np.testing.assert_array_equal(solver.solve(sources), agmap.distance(V, F, sources))
    u, direction = solver.solve_map(0)
    np.testing.assert_array_equal(u, solver.solve([0]))
    assert direction.shape == (len(V), 3)
    reached = (u > 0)
    np.testing.assert_allclose(np.linalg.norm(direction[reached], axis=1), 1.0, atol=1e-9)
    path = solver.trace_path(u, direction, 500)
    assert path.source == 0
    assert np.all(np.diff(path.values) < 0)
    np.testing.assert_array_equal(path.points[0], V[500])


def test_gil_is_released_while_solving(meshes_dir):
    # While a solve runs in a thread, this thread keeps running Python code. Were the GIL held,
    # this loop could not run at all between the worker's start and the solve's return (the
    # worker would give it up only back in the interpreter); measured: about 10^5 iterations.
    V, F = read_obj(os.path.join(meshes_dir, "fandisk.obj"))
    solver = agmap.Solver(V, F, metric="euclidean")
    started = threading.Event()
    result = {}

    def work():
        started.set()
        result["u"] = solver.solve([0])

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    iterations = 0
    while worker.is_alive():
        iterations += 1
    worker.join()
    assert result["u"].shape == (len(V),)
    assert iterations > 1000


def test_point_cloud_equals_the_cli_on_a_ply(tmp_path, agmap_binary, meshes_dir):
    V, _ = read_obj(os.path.join(meshes_dir, "woody.obj"))
    ply = tmp_path / "woody.ply"
    with open(ply, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(V)}\nproperty double x\nproperty double y\n"
                "property double z\nend_header\n")
        for p in V:
            f.write("%.17g %.17g %.17g\n" % tuple(p))
    for flags, kwargs in (([], {}), (["--metric", "euclidean"], {"metric": "euclidean"})):
        r = run_cli(agmap_binary, ["bake", str(ply), "-o", str(tmp_path / "out.ply"), "--source-vertex", "3",
                                   "--dump-values", str(tmp_path / "u.txt"), "--quiet"] + flags)
        assert r.returncode == 0, r.stderr
        cli = read_dump(tmp_path / "u.txt")
        np.testing.assert_allclose(agmap.distance_points(V, [3], **kwargs), cli, rtol=6e-9, atol=0)
    solver = agmap.PointSolver(V, metric="euclidean")
    np.testing.assert_allclose(np.linalg.norm(solver.normals, axis=1), 1.0, atol=1e-12)
    # With the normals given, the same map as estimating those same normals.
    np.testing.assert_array_equal(agmap.distance_points(V, [3], normals=solver.normals, metric="euclidean"),
                                  solver.solve([3]))


def grid(n=41):
    """A flat n x n grid over the unit square, split into triangles."""
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    V = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)])
    i = np.arange(n - 1)
    a = (i[:, None] * n + i[None, :]).ravel()
    F = np.concatenate([np.column_stack([a, a + 1, a + n + 1]), np.column_stack([a, a + n + 1, a + n])])
    return V, F


def test_isocontours_and_paths_on_a_grid():
    V, F = grid()
    centre = 20 * 41 + 20
    u = agmap.distance(V, F, [centre], metric="euclidean")
    curves = agmap.isocontours(V, F, u, [0.2, 0.35])
    assert len(curves) == 2
    for c in curves:
        assert c.closed and len(c) > 20
        np.testing.assert_array_equal(c.values, c.level)
        r = np.linalg.norm(c.points - V[centre], axis=1)
        # The TI map on a regular grid: measured within 0.4% of the radius.
        np.testing.assert_allclose(r, c.level, rtol=0.01)
    # A count: that many levels evenly inside the reached range, as --isocontours N.
    levels = sorted({c.level for c in agmap.isocontours(V, F, u, 3)})
    np.testing.assert_allclose(levels, u.max() * np.array([1, 2, 3]) / 4, rtol=1e-12)
    path = agmap.trace_path(V, F, u, 0)
    assert path.source == centre
    np.testing.assert_array_equal(path.points[-1], V[centre])
    length = np.sum(np.linalg.norm(np.diff(path.points, axis=0), axis=1))
    assert length < np.linalg.norm(V[0] - V[centre]) * 1.02


def test_bad_input_raises_value_error_with_the_cli_message(tmp_path, agmap_binary, meshes_dir):
    path = os.path.join(meshes_dir, "woody.obj")
    V, F = read_obj(path)
    # The library's message is the one the CLI prints after "agmap: FILE: ".
    r = run_cli(agmap_binary, ["bake", path, "-o", str(tmp_path / "o.glb"), "--source-vertex", "0", "--B", "1",
                               "--anisotropy", "2"])
    assert r.returncode == 1
    with pytest.raises(ValueError) as e:
        agmap.distance(V, F, [0], B=1, anisotropy=2)
    assert r.stderr == f"agmap: {path}: {e.value}\n"
    assert str(e.value) == "curvature speed: give --B or --anisotropy, not both"

    cases = [
        (lambda: agmap.distance(V, F, [len(V)]), f"sources: vertex {len(V)} is out of range (there are {len(V)} rows, numbered from 0)"),
        (lambda: agmap.distance(V, F, []), "sources: no source vertex given"),
        (lambda: agmap.distance(V, F, [0], metric="taxicab"),
         "metric: unknown metric 'taxicab' (expected euclidean, l1, curvature or curvature-variation)"),
        (lambda: agmap.distance(V[:, :2], F, [0]), "V: expected a #V x 3 array, got shape (694, 2)"),
        (lambda: agmap.distance(V, F.astype(float), [0]), "F: expected integer vertex indices, got dtype float64"),
        (lambda: agmap.distance(V, F, [0.5]), "sources: expected integer vertex indices, got dtype float64"),
        (lambda: agmap.distance(np.where(np.arange(len(V))[:, None] == 4, np.nan, V), F, [0]), "V: row 4 is not finite"),
        (lambda: agmap.distance_points(V, [0], solver="ts"), "solver: ts needs triangles; a point cloud has none"),
        (lambda: agmap.Solver(V, F, anisotropy=0.5), "anisotropy: 0.5 is out of range (must be 1 to 1000)"),
        (lambda: agmap.isocontours(V, F, np.zeros(3), [1.0]), "u: 3 values for 694 rows of V"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError) as e:
            call()
        assert str(e.value) == message
