# Shared by the pytest files: where the built binary, the data and a scratch folder are, set by
# tests/CMakeLists.txt through the environment (PYTHONPATH points at the built module).
import os
import subprocess

import numpy as np
import pytest


def env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set: run these tests through ctest (tests/CMakeLists.txt sets it)")
    return value


@pytest.fixture(scope="session")
def agmap_binary():
    return env_path("AGMAP_BINARY")


@pytest.fixture(scope="session")
def meshes_dir():
    return os.path.join(env_path("AGMAP_SHARED_DIR"), "data", "meshes")


def read_obj(path):
    """V (#V x 3 float64) and F (#F x 3 int64) from an OBJ's `v` and `f` lines, polygons as fans:
    the CLI's numbering of `--source-vertex` and `--dump-values`."""
    V, F = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                V.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                ids = [int(c.split("/")[0]) - 1 for c in parts[1:]]
                F.extend([ids[0], ids[k - 1], ids[k]] for k in range(2, len(ids)))
    return np.array(V, dtype=np.float64), np.array(F, dtype=np.int64)


def read_dump(path):
    """--dump-values: one value per line, `inf` where unreached (the library's -1)."""
    with open(path) as f:
        return np.array([-1.0 if w == "inf" else float(w) for w in f.read().split()])


def run_cli(binary, args):
    return subprocess.run([binary] + args, capture_output=True, text=True)
