# The installed agmap as its users get it, from the Release build (nothing is rebuilt but the
# consumer's one file): `cmake --install` into a scratch prefix and a CMake project outside the
# tree that finds it, links agmap::agmap and bakes with agmap_bake(); the Python module from the
# prefix; `cpack -G DEB`, its name and Depends, and the package unpacked by `dpkg -x` and run.
import glob
import os
import subprocess
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "python"))
from conftest import env_path, read_dump, run_cli  # noqa: E402


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(args)}\n{r.stdout}\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def build_dir():
    return env_path("AGMAP_BUILD_DIR")


@pytest.fixture(scope="module")
def woody():
    return os.path.join(env_path("AGMAP_SHARED_DIR"), "data", "meshes", "woody.obj")


@pytest.fixture(scope="module")
def cli_values(tmp_path_factory, woody):
    """The build's own CLI on woody.obj from vertex 7 (default metric), as --dump-values."""
    d = tmp_path_factory.mktemp("cli")
    run([env_path("AGMAP_BINARY"), "bake", woody, "-o", str(d / "o.glb"), "--source-vertex", "7",
         "--dump-values", str(d / "u.txt"), "--quiet"])
    return read_dump(d / "u.txt")


def module_check(python_path, woody, expected):
    """Imports agmap from python_path alone and checks its map; returns the module's file."""
    code = ("import sys, numpy as np, agmap; sys.path.insert(0, sys.argv[3]); from conftest import read_obj; "
            "V, F = read_obj(sys.argv[1]); u = agmap.distance(V, F, [7]); "
            "np.testing.assert_allclose(u, np.loadtxt(sys.argv[2]), rtol=6e-9, atol=0); print(agmap.__file__)")
    np.savetxt(os.path.join(os.path.dirname(python_path), "expected.txt"), expected, fmt="%.17g")
    env = dict(os.environ, PYTHONPATH=python_path)
    r = run([sys.executable, "-c", code, woody, os.path.join(os.path.dirname(python_path), "expected.txt"),
             os.path.join(os.path.dirname(__file__), "..", "python")], env=env)
    return r.stdout.strip()


def owner_package(lib):
    """The Debian package that installed a library file (dpkg -S knows the paths as installed:
    /lib/... on a merged /usr, symlinks by their own name)."""
    real = os.path.realpath(lib)
    for candidate in (lib, real, real.replace("/usr/lib/", "/lib/", 1)):
        owner = subprocess.run(["dpkg", "-S", candidate], capture_output=True, text=True)
        if owner.returncode == 0:
            return owner.stdout.split(":")[0]
    return ""


def test_install_and_a_consumer_project(tmp_path, build_dir, woody, cli_values):
    prefix = tmp_path / "prefix"
    run(["cmake", "--install", build_dir, "--prefix", str(prefix)])
    for f in ["bin/agmap", "include/agmap/agmap.h", "include/agmap/error.h", "lib/cmake/agmap/agmapConfig.cmake",
              "lib/cmake/agmap/agmapConfigVersion.cmake", "lib/cmake/agmap/AgmapBake.cmake", "share/doc/agmap/copyright",
              "lib/agmap/libagmap_oiio.so"]:
        assert (prefix / f).exists(), f
    assert glob.glob(str(prefix / "lib" / "libagmap.so.*"))
    assert glob.glob(str(prefix / "lib/python3/dist-packages/agmap.cpython-*.so"))

    # The consumer: find_package(agmap CONFIG REQUIRED), agmap::agmap, agmap_bake().
    source = os.path.join(env_path("AGMAP_SOURCE_DIR"), "samples", "library_project")
    build = tmp_path / "consumer"
    run(["cmake", "-S", source, "-B", str(build), f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release"])
    cache = (build / "CMakeCache.txt").read_text()
    assert f"AGMAP_EXECUTABLE:FILEPATH={prefix}/bin/agmap" in cache
    run(["cmake", "--build", str(build)])
    assert (build / "assets" / "duck_ag.glb").stat().st_size > 0
    out = run([str(build / "agmap_distance"), woody, "7"]).stdout.split()
    np.testing.assert_allclose([-1.0 if w == "inf" else float(w) for w in out], cli_values, rtol=6e-9, atol=0)
    # The installed library, not the build tree's.
    ldd = run(["ldd", str(build / "agmap_distance")]).stdout
    assert f"{prefix}/lib/libagmap.so" in ldd

    module = module_check(str(prefix / "lib/python3/dist-packages"), woody, cli_values)
    assert module.startswith(str(prefix))


def test_deb_package(tmp_path, build_dir, woody, cli_values):
    out = tmp_path / "deb"
    run(["cpack", "-G", "DEB", "--config", os.path.join(build_dir, "CPackConfig.cmake"), "-B", str(out)])
    version = run([env_path("AGMAP_BINARY"), "--version"]).stdout.split()[1]  # "agmap 0.1.0 (git:...)"
    deb = out / f"agmap_{version}_amd64.deb"
    assert deb.exists(), os.listdir(out)
    depends = run(["dpkg-deb", "-f", str(deb), "Depends"]).stdout.strip()
    names = {d.strip().split()[0] for d in depends.replace("|", ",").split(",")}
    # The OpenImageIO module's library is among them (dpkg-shlibdeps reads every ELF file).
    assert {"python3", "python3-numpy", "libc6", "libstdc++6", "libtbb12", "libopenimageio2.4"} <= names, depends

    root = tmp_path / "root"
    run(["dpkg", "-x", str(deb), str(root)])
    elves = [p for p in glob.glob(str(root / "usr" / "**" / "*"), recursive=True)
             if os.path.isfile(p) and not os.path.islink(p) and open(p, "rb").read(4) == b"\x7fELF"]
    assert any(p.endswith("/usr/bin/agmap") for p in elves)
    # Every shared library an ELF file of the package links directly (its NEEDED entries; what
    # those need in turn their own packages depend on) comes from the package itself or from a
    # Debian package that Depends names.
    env = dict(os.environ, LD_LIBRARY_PATH=str(root / "usr" / "lib"))
    for elf in elves:
        needed = [line.split()[-1] for line in run(["objdump", "-p", elf]).stdout.splitlines()
                  if line.split()[:1] == ["NEEDED"]]
        resolved = {}
        for line in run(["ldd", elf], env=env).stdout.splitlines():
            if "=>" in line:
                name, rest = line.split("=>")
                resolved[name.strip()] = rest.split("(")[0].strip()
            elif line.strip().startswith("/"):  # the dynamic loader, by its path
                path = line.split("(")[0].strip()
                resolved[os.path.basename(path)] = path
        for name in needed:
            lib = resolved.get(name, "")
            assert lib and lib != "not found", f"{elf}: {name} not found"
            if lib.startswith(str(root)):
                continue
            package = owner_package(lib)
            assert package in names, f"{elf} needs {lib} from {package or '?'}, which Depends ({depends}) lacks"

    # The unpacked binary and module work from the scratch root.
    d = tmp_path / "run"
    d.mkdir()
    run([str(root / "usr/bin/agmap"), "bake", woody, "-o", str(d / "o.glb"), "--source-vertex", "7",
         "--dump-values", str(d / "u.txt"), "--quiet"])
    np.testing.assert_array_equal(read_dump(d / "u.txt"), cli_values)
    # A texture, through the package's own OpenImageIO module (named, so that the build tree's
    # module, agmap's last fallback, cannot stand in for it).
    duck = os.path.join(env_path("AGMAP_SOURCE_DIR"), "samples", "duck", "Duck.glb")
    env = dict(os.environ, AGMAP_OIIO_MODULE=str(root / "usr/lib/agmap/libagmap_oiio.so"))
    run([str(root / "usr/bin/agmap"), "bake", duck, "-o", str(d / "duck.glb"), "--source-vertex", "0",
         "--texture", str(d / "duck.png"), "--texture-size", "256", "--padding", "2", "--quiet"], env=env)
    assert (d / "duck.png").stat().st_size > 0
    module = module_check(str(root / "usr/lib/python3/dist-packages"), woody, cli_values)
    assert module.startswith(str(root))
