"""What the addon hands to the agmap binary and reads back, as plain Python and numpy (no bpy), so
that it can be tested on its own: a binary glTF (.glb) per object in, agmap's baked .glb back
(its _AG_DISTANCE, _AG_REACHED and atlas UVs read as arrays), the batch manifest, the command
line, agmap's manifest schema (the option ranges and defaults), reports and progress lines."""

import json
import math
import os
import re
import struct

import numpy as np

PROGRESS_LINE = re.compile(r"^agmap: \[\s*(\d+)%\]\s*(.*)$")
BATCH_LINE = re.compile(r"^agmap: \[(\d+)/(\d+)\]\s*(\S+)\s*(.*)$")
UNREACHED_LINE = re.compile(r"unreached", re.IGNORECASE)
# agmap's warning: "agmap: warning: FILE: 7746 of 7958 vertices of mesh 'Suzanne' unreached: 2 of its 3
# parts have no source (--source-per-part puts one on each)" -> the reason after "unreached:".
UNREACHED_WHY = re.compile(r"unreached:\s*([^(;]+)")

GLB_MAGIC = 0x46546C67
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942
COMPONENT_DTYPE = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
TYPE_COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


# --- the glTF both ways -------------------------------------------------------------------------

def split_corner_uvs(vertex_count, corner_vertex, corner_uv):
    """glTF has one UV per vertex: a vertex whose corners carry different UVs becomes several.
    In: corner_vertex (#corners ints), corner_uv (#corners x 2). Out: (vertex_of_corner,
    original_vertex, vertex_uv) where output vertex i < vertex_count is input vertex i (with the UV
    of its first corner; (0, 0) for a vertex on no corner) and the copies follow, so input vertex
    numbers, and agmap's source and value numbering, stay Blender's."""
    corner_vertex = np.asarray(corner_vertex, dtype=np.int64)
    uv = np.ascontiguousarray(corner_uv, dtype=np.float32).reshape(-1, 2)
    if len(corner_vertex) == 0:
        return (np.zeros(0, np.uint32), np.arange(vertex_count, dtype=np.int64),
                np.zeros((vertex_count, 2), np.float32))
    bits = uv.view(np.uint32).astype(np.int64)
    keys = np.stack([corner_vertex, bits[:, 0], bits[:, 1]], axis=1)
    unique, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    key_vertex = unique[:, 0]
    # The key first met (in corner order) of each vertex keeps the vertex's own number.
    order = np.lexsort((first, key_vertex))
    is_primary = np.zeros(len(unique), bool)
    sorted_vertex = key_vertex[order]
    is_primary[order[np.r_[True, sorted_vertex[1:] != sorted_vertex[:-1]]]] = True
    number = np.empty(len(unique), np.int64)
    number[is_primary] = key_vertex[is_primary]
    copies = np.flatnonzero(~is_primary)
    copies = copies[np.argsort(first[copies], kind="stable")]
    number[copies] = vertex_count + np.arange(len(copies))
    original = np.concatenate([np.arange(vertex_count, dtype=np.int64), key_vertex[copies]])
    vertex_uv = np.zeros((len(original), 2), np.float32)
    vertex_uv[number] = uv[first]
    return number[inverse].astype(np.uint32), original, vertex_uv


def write_glb(path, name, positions, triangles, uvs=None):
    """A binary glTF with one mesh of one triangle primitive: positions (#V x 3), triangles
    (#T x 3 indices), uvs (#V x 2, glTF convention: v down) as TEXCOORD_0."""
    positions = np.ascontiguousarray(positions, dtype=np.float32).reshape(-1, 3)
    indices = np.ascontiguousarray(triangles, dtype=np.uint32).reshape(-1)
    blobs, views, accessors = [], [], []
    offset = 0

    def add(array, target, accessor):
        nonlocal offset
        data = array.tobytes()
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(data), "target": target})
        accessor["bufferView"] = len(views) - 1
        accessors.append(accessor)
        pad = (-len(data)) % 4
        blobs.append(data + b"\0" * pad)
        offset += len(data) + pad
        return len(accessors) - 1

    lo = positions.min(axis=0) if len(positions) else np.zeros(3)
    hi = positions.max(axis=0) if len(positions) else np.zeros(3)
    attributes = {"POSITION": add(positions, 34962, {"componentType": 5126, "count": len(positions), "type": "VEC3",
                                                      "min": [float(x) for x in lo], "max": [float(x) for x in hi]})}
    if uvs is not None:
        uvs = np.ascontiguousarray(uvs, dtype=np.float32).reshape(-1, 2)
        attributes["TEXCOORD_0"] = add(uvs, 34962, {"componentType": 5126, "count": len(uvs), "type": "VEC2"})
    index_accessor = add(indices, 34963, {"componentType": 5125, "count": len(indices), "type": "SCALAR"})
    doc = {
        "asset": {"version": "2.0", "generator": "agmap Blender addon"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": name, "mesh": 0}],
        "meshes": [{"name": name, "primitives": [{"attributes": attributes, "indices": index_accessor, "mode": 4}]}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": offset}],
    }
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * ((-len(text)) % 4)
    binary = b"".join(blobs)
    total = 12 + 8 + len(text) + 8 + len(binary)
    with open(path, "wb") as out:
        out.write(struct.pack("<III", GLB_MAGIC, 2, total))
        out.write(struct.pack("<II", len(text), CHUNK_JSON))
        out.write(text)
        out.write(struct.pack("<II", len(binary), CHUNK_BIN))
        out.write(binary)


class Glb:
    """A .glb read for its accessors: Glb(path).accessor(i) is a numpy array (count x components),
    normalised integers as floats in [0, 1]."""

    def __init__(self, path):
        with open(path, "rb") as f:
            data = f.read()
        if len(data) < 20:
            raise ValueError("%s: not a binary glTF (too short)" % path)
        magic, _version, _length = struct.unpack_from("<III", data, 0)
        if magic != GLB_MAGIC:
            raise ValueError("%s: not a binary glTF" % path)
        self.path = path
        self.json, self.bin = None, b""
        pos = 12
        while pos + 8 <= len(data):
            size, kind = struct.unpack_from("<II", data, pos)
            chunk = data[pos + 8:pos + 8 + size]
            if kind == CHUNK_JSON:
                self.json = json.loads(chunk.decode("utf-8"))
            elif kind == CHUNK_BIN:
                self.bin = chunk
            pos += 8 + size
        if self.json is None:
            raise ValueError("%s: no JSON chunk" % path)

    def accessor(self, index):
        a = self.json["accessors"][index]
        dtype = np.dtype(COMPONENT_DTYPE[a["componentType"]]).newbyteorder("<")
        comps = TYPE_COUNT[a["type"]]
        count = a["count"]
        if "sparse" in a or "bufferView" not in a:
            raise ValueError("%s: accessor %d is sparse or has no bufferView" % (self.path, index))
        view = self.json["bufferViews"][a["bufferView"]]
        if view.get("buffer", 0) != 0:
            raise ValueError("%s: accessor %d is not in the GLB's own buffer" % (self.path, index))
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        elem = dtype.itemsize * comps
        stride = view.get("byteStride", elem) or elem
        if stride == elem:
            out = np.frombuffer(self.bin, dtype=dtype, count=count * comps, offset=start).reshape(count, comps)
        else:
            rows = np.frombuffer(self.bin, dtype=np.uint8, count=(count - 1) * stride + elem, offset=start)
            out = np.lib.stride_tricks.as_strided(rows, shape=(count, elem), strides=(stride, 1))
            out = np.ascontiguousarray(out).view(dtype).reshape(count, comps)
        if a.get("normalized") and dtype.kind in "iu":
            out = out.astype(np.float32) / np.float32(np.iinfo(dtype).max)
        return out

    def primitive(self, mesh=0, index=0):
        return self.json["meshes"][mesh]["primitives"][index]

    def attribute(self, name, mesh=0, index=0):
        """The attribute of one primitive, or None when it has none of that name."""
        acc = self.primitive(mesh, index)["attributes"].get(name)
        return None if acc is None else self.accessor(acc)

    def indices(self, mesh=0, index=0):
        prim = self.primitive(mesh, index)
        if "indices" not in prim:
            return None
        return self.accessor(prim["indices"]).reshape(-1).astype(np.int64)


def read_map(glb, vertex_count):
    """agmap's baked copy of our .glb: (distance, reached) per input vertex, as float32 and bool
    arrays. agmap keeps the input's vertices first (vertex copies for a new UV set come after), so
    the first vertex_count values are Blender's vertices. Unreached vertices get -1 whatever agmap
    stored there (-1 by default, NaN with --unreached-value nan, or older agmap's NaN)."""
    d = glb.attribute("_AG_DISTANCE")
    if d is None:
        raise ValueError("agmap's output has no _AG_DISTANCE on the mesh")
    d = d.reshape(-1)
    if len(d) < vertex_count:
        raise ValueError("agmap returned %d values for %d vertices" % (len(d), vertex_count))
    d = d[:vertex_count].astype(np.float32)
    r = glb.attribute("_AG_REACHED")
    reached = np.isfinite(d) & (d >= 0)
    if r is not None:
        reached &= r.reshape(-1)[:vertex_count] > 0.5
    return np.where(reached, d, np.float32(-1.0)).astype(np.float32), reached


def read_corner_uvs(glb, uv_set, corner_count):
    """The UVs of TEXCOORD_<uv_set> at each triangle corner of the mesh, in the order of our
    triangles (agmap writes the corners of a new UV set in the input's triangle order), converted to
    Blender's convention (v up). Returns a (corner_count x 2) float32 array."""
    uv = glb.attribute("TEXCOORD_%d" % uv_set)
    if uv is None:
        raise ValueError("agmap's output has no TEXCOORD_%d" % uv_set)
    idx = glb.indices()
    if idx is None or len(idx) != corner_count:
        raise ValueError("agmap's output has %s triangle corners for our %d"
                         % ("no" if idx is None else len(idx), corner_count))
    out = uv[idx].astype(np.float32)
    out[:, 1] = 1.0 - out[:, 1]
    return out


# --- the job ------------------------------------------------------------------------------------

def job_options(settings, sources=(), source_points=(), files=None):
    """The bake options of one object as a manifest job's fields (bake flags without their dashes):
    settings is the panel's dict; files a dict with output, curves_json, texture, report."""
    files = files or {}
    opts = {"metric": settings["metric"]}
    if sources:
        opts["source-vertex"] = [int(v) for v in sources]
    if source_points:
        opts["source-point"] = [[float(x) for x in p] for p in source_points]
    if settings["metric"] in ("curvature", "curvature-variation"):
        strength = settings.get("strength", "DEFAULT")
        if strength == "B":
            opts["B"] = float(settings["b"])
        elif strength == "ANISOTROPY":
            opts["anisotropy"] = float(settings["anisotropy"])
    for name, key in (("isocontours", "isocontours"), ("paths", "paths"), ("offsets", "offsets")):
        if settings.get(key, 0) > 0:
            opts[name] = int(settings[key])
    for name, key in (("medial-axis", "medial_axis"), ("ridges", "ridges"), ("valleys", "valleys"),
                      ("source-per-part", "source_per_part")):
        if settings.get(key):
            opts[name] = True
    if files.get("curves_json"):
        opts["curves-json"] = files["curves_json"]
    if files.get("texture"):
        opts["texture"] = files["texture"]
        opts["texture-size"] = int(settings["texture_size"])
    if files.get("report"):
        opts["report"] = files["report"]
    return opts


def bake_command(binary, input_path, output_path, options, threads=0):
    """`agmap bake` for one job: its fields as flags (repeatable lists repeated, number lists
    comma-joined, points as X,Y,Z)."""
    cmd = [binary, "bake", input_path, "-o", output_path]
    if threads > 0:
        cmd += ["--threads", str(int(threads))]
    for name, value in options.items():
        flag = "--" + name
        if value is True:
            cmd.append(flag)
        elif value is False or value is None:
            continue
        elif isinstance(value, list) and value and isinstance(value[0], list):
            for p in value:
                cmd += [flag, ",".join("%.9g" % x for x in p)]
        elif isinstance(value, list) and name in ("source-vertex", "path-from"):
            for v in value:
                cmd += [flag, str(int(v))]
        elif isinstance(value, list):
            cmd += [flag, ",".join("%.9g" % x for x in value)]
        elif isinstance(value, float):
            cmd += [flag, "%.9g" % value]
        else:
            cmd += [flag, str(value)]
    return cmd


def write_manifest(path, jobs):
    """jobs: [(input, output, options)] -> an `agmap batch` manifest."""
    doc = {"jobs": [dict(options, input=inp, output=out) for inp, out, options in jobs]}
    with open(path, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1)


def batch_command(binary, manifest_path, threads=0):
    # --force: the job folder is new, but say it: the addon wants a bake, never a skip.
    cmd = [binary, "batch", manifest_path, "--force"]
    if threads > 0:
        cmd += ["--threads", str(int(threads))]
    return cmd


# --- what agmap says ----------------------------------------------------------------------------

def read_report(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def texture_info(report):
    """(uv_set, atlas_reason) of the first baked texture: atlas_reason is None when agmap baked on
    the UVs it was given."""
    for t in report.get("textures", []):
        if t.get("uv_source") == "atlas":
            return int(t.get("uv_set", 0)), t.get("atlas_reason", "no usable UVs")
        return int(t.get("uv_set", 0)), None
    return None, None


def partial_map(reached, report=None, messages=()):
    """A sentence on the part of the mesh no source reaches, or None when the map covers it all:
    the unreached share, and why: the report's parts without a source (agmap's report per mesh:
    parts, parts_without_source), else agmap's own warning line, else a general reason."""
    total = int(len(reached))
    unreached = total - int(np.count_nonzero(reached))
    if total == 0 or unreached == 0:
        return None
    why = None
    for m in (report or {}).get("meshes", []):
        parts, without = m.get("parts"), m.get("parts_without_source")
        if isinstance(parts, int) and isinstance(without, int) and without > 0:
            why = "%d of its %d parts %s no source" % (without, parts, "has" if without == 1 else "have")
    if why is None:
        for line in messages:
            m = UNREACHED_WHY.search(line)
            if m:
                why = m.group(1).strip()
                break
    if why is None:
        why = "no source reaches them (a separate part without a source, or a vertex on no face)"
    return "%d of %d vertices (%.1f%%) unreached: %s; they hold ag_distance -1 and ag_reached False" % (
        unreached, total, 100.0 * unreached / total, why)


def parse_progress(line):
    """'agmap: [ 42%] solve' -> (0.42, 'solve'); batch's 'agmap: [2/3] baked job 2 (...)' ->
    (0.667, 'baked job 2 (...)'); anything else -> None."""
    line = line.strip()
    m = PROGRESS_LINE.match(line)
    if m:
        return int(m.group(1)) / 100.0, m.group(2)
    m = BATCH_LINE.match(line)
    if m and int(m.group(2)) > 0:
        return int(m.group(1)) / int(m.group(2)), (m.group(3) + " " + m.group(4)).strip()
    return None


def error_text(stderr_lines, returncode):
    lines = [l.strip() for l in stderr_lines if l.strip() and parse_progress(l) is None
             and not UNREACHED_LINE.search(l)]
    if lines:
        return lines[-1]
    return "agmap failed with exit code %d" % returncode


# --- the schema: option ranges and defaults -----------------------------------------------------

def option_specs(schema):
    """agmap manifest-schema -> {option: {"kind", "min", "max", "default", "choices", "description"}}
    for every bake option (kind: "boolean", "integer", "number", "string", "choice", "list")."""
    props = schema.get("properties", {}).get("defaults", {}).get("properties", {})
    out = {}
    for name, p in props.items():
        spec = {"description": p.get("description", ""), "default": p.get("default"),
                "min": None, "max": None, "choices": None}
        body = p
        if "oneOf" in p:
            body = next((alt for alt in p["oneOf"] if alt.get("type") in ("number", "integer")), p["oneOf"][0])
            words = [w for alt in p["oneOf"] for w in alt.get("enum", [])]
            if words:
                spec["choices"] = words
        if "enum" in body:
            spec["kind"], spec["choices"] = "choice", list(body["enum"])
        elif body.get("type") in ("number", "integer", "boolean", "string"):
            spec["kind"] = body["type"]
        else:
            spec["kind"] = "list"
        spec["min"] = body.get("minimum")
        spec["max"] = body.get("maximum")
        out[name] = spec
    return out


# --- colours ------------------------------------------------------------------------------------

VIRIDIS = np.array([
    (0.2777273272234177, 0.005407344544966578, 0.3340998053353061),
    (0.1050930431085774, 1.404613529898575, 1.384590162594685),
    (-0.3308618287255563, 0.214847559468213, 0.09509516302823659),
    (-4.634230498983486, -5.799100973351585, -19.33244095627987),
    (6.228269936347081, 14.17993336680509, 56.69055260068105),
    (4.776384997670288, -13.74514537774601, -65.35303263337234),
    (-5.435455855934631, 4.645852612178535, 26.3124352495832),
])


def colours_of(values, reached):
    """RGBA per value (viridis by its published polynomial fit over the reached range); unreached
    vertices are grey. Returns (#V x 4) float32."""
    values = np.asarray(values, dtype=np.float64)
    out = np.full((len(values), 4), 0.5, np.float32)
    out[:, 3] = 1.0
    if not np.any(reached):
        return out
    lo, hi = float(values[reached].min()), float(values[reached].max())
    t = np.clip((values[reached] - lo) / (hi - lo), 0.0, 1.0) if hi > lo else np.zeros(int(np.count_nonzero(reached)))
    rgb = np.zeros((len(t), 3))
    for c in VIRIDIS[::-1]:
        rgb = rgb * t[:, None] + c
    out[reached, :3] = np.clip(rgb, 0.0, 1.0)
    return out


def colour_of(value, lo, hi):
    """One colour, as colours_of (kept for scripts that called it)."""
    if not math.isfinite(value) or hi <= lo:
        return (0.5, 0.5, 0.5, 1.0)
    t = min(1.0, max(0.0, (value - lo) / (hi - lo)))
    rgb = np.zeros(3)
    for c in VIRIDIS[::-1]:
        rgb = rgb * t + c
    rgb = np.clip(rgb, 0.0, 1.0)
    return (float(rgb[0]), float(rgb[1]), float(rgb[2]), 1.0)


def read_curves(path):
    """agmap --curves-json: {"curves": [{"kind", "points", "values", "closed", ...}]}.
    Returns {kind: [(points, values, closed), ...]}."""
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    by_kind = {}
    for c in doc.get("curves", []):
        by_kind.setdefault(c["kind"], []).append((c["points"], c.get("values", []), bool(c.get("closed"))))
    return by_kind


def binary_candidates(preference_path, environ=None, addon_dir=None, platform=None):
    """Where the addon looks for agmap, in order: [(place, path or None)]. Blender started from the
    macOS Dock or the Windows Start menu has no shell PATH, so common install folders are tried
    too, and the panel lists every place when none has it."""
    environ = os.environ if environ is None else environ
    platform = platform or os.sys.platform
    exe = "agmap.exe" if platform.startswith("win") else "agmap"
    places = [("the addon's preferences", preference_path or None),
              ("$AGMAP_BINARY", environ.get("AGMAP_BINARY") or None)]
    for d in environ.get("PATH", "").split(os.pathsep):
        if d:
            places.append(("PATH", os.path.join(d, exe)))
    home = os.path.expanduser("~")
    extra = [os.path.join(home, ".local", "bin", exe), "/usr/local/bin/agmap", "/opt/homebrew/bin/agmap",
             "/usr/bin/agmap", "/opt/agmap/bin/agmap"]
    if platform.startswith("win"):
        local = environ.get("LOCALAPPDATA", os.path.join(home, "AppData", "Local"))
        extra = [os.path.join(local, "Programs", "agmap", "bin", exe),
                 os.path.join(environ.get("ProgramFiles", "C:\\Program Files"), "agmap", "bin", exe)]
    if addon_dir:
        extra.insert(0, os.path.join(addon_dir, "bin", exe))
    seen = {p for _, p in places if p}
    for p in extra:
        if p not in seen:
            places.append(("install folder", p))
            seen.add(p)
    return places


def find_binary(candidates):
    """(path, looked): the first executable candidate, and every place looked at."""
    looked = []
    for k, (place, path) in enumerate(candidates):
        if not path:
            looked.append("%s: not set" % place)
            continue
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path, looked
        looked.append(path)
        if k == 0:
            break  # a path set in the preferences is what the user wants: no silent fallback
    return None, looked
