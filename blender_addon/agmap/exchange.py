"""What the addon hands to the agmap binary and reads back, as plain Python (no bpy), so that it
can be tested on its own: an OBJ in Blender's vertex order, the command line, and the parsers of
agmap's --dump-values, --curves-json and progress lines."""

import json
import math
import re

PROGRESS_LINE = re.compile(r"^agmap: \[\s*(\d+)%\]\s*(.*)$")


def write_obj(path, vertices, polygons, uvs=None):
    """vertices: sequence of (x, y, z); polygons: sequences of vertex indices (0-based); uvs: None,
    or per polygon a sequence of (u, v) per corner (Blender's UV map: v up, as OBJ's vt).
    The OBJ keeps Blender's vertex order, which is agmap's input-vertex numbering for OBJ. With
    uvs, each distinct (u, v) is one vt line and faces are written f v/vt, so that agmap bakes
    --texture on Blender's own UVs (it makes an atlas only when they overlap)."""
    with open(path, "w", encoding="ascii") as out:
        out.write("# written by the agmap Blender addon\n")
        for x, y, z in vertices:
            out.write("v %.9g %.9g %.9g\n" % (x, y, z))
        if uvs is None:
            for poly in polygons:
                out.write("f " + " ".join(str(i + 1) for i in poly) + "\n")
            return
        index_of = {}
        faces = []
        for poly, corner_uvs in zip(polygons, uvs):
            face = []
            for i, (u, v) in zip(poly, corner_uvs):
                key = ("%.9g" % u, "%.9g" % v)
                if key not in index_of:
                    index_of[key] = len(index_of) + 1
                    out.write("vt %s %s\n" % key)
                face.append("%d/%d" % (i + 1, index_of[key]))
            faces.append(face)
        for face in faces:
            out.write("f " + " ".join(face) + "\n")


def command_line(binary, obj_path, out_glb, settings, sources=(), source_points=(),
                 dump_path=None, curves_path=None, texture_path=None, report_path=None):
    """settings: a dict with the panel's values (metric, b, anisotropy, isocontours, paths,
    offsets, medial_axis, ridges, valleys, texture_size, use_b)."""
    cmd = [binary, "bake", obj_path, "-o", out_glb, "--metric", settings["metric"]]
    for v in sources:
        cmd += ["--source-vertex", str(int(v))]
    for p in source_points:
        cmd += ["--source-point", "%.9g,%.9g,%.9g" % tuple(p)]
    if settings["metric"] in ("curvature", "curvature-variation"):
        if settings.get("use_b"):
            cmd += ["--B", "%.9g" % settings["b"]]
        elif settings.get("anisotropy", 0) > 1:
            cmd += ["--anisotropy", "%.9g" % settings["anisotropy"]]
    if settings.get("isocontours", 0) > 0:
        cmd += ["--isocontours", str(int(settings["isocontours"]))]
    if settings.get("paths", 0) > 0:
        cmd += ["--paths", str(int(settings["paths"]))]
    if settings.get("offsets", 0) > 0:
        cmd += ["--offsets", str(int(settings["offsets"]))]
    if settings.get("medial_axis"):
        cmd += ["--medial-axis"]
    if settings.get("ridges"):
        cmd += ["--ridges"]
    if settings.get("valleys"):
        cmd += ["--valleys"]
    if dump_path:
        cmd += ["--dump-values", dump_path]
    if curves_path:
        cmd += ["--curves-json", curves_path]
    if texture_path:
        cmd += ["--texture", texture_path, "--texture-size", str(int(settings.get("texture_size", 1024)))]
    if report_path:
        cmd += ["--report", report_path]
    return cmd


def texture_warnings(report_path):
    """agmap --report: for each mesh whose texture agmap baked on its own UV atlas (the UVs it was
    given overlap, leave the unit square or are missing), a sentence saying why. Such an image does
    not line up with the mesh's UV map in Blender."""
    try:
        with open(report_path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError):
        return []
    out = []
    for t in doc.get("textures", []):
        if t.get("uv_source") == "atlas":
            out.append("the texture was baked on agmap's own UV atlas, not on the mesh's UV map (%s), "
                       "so it does not line up with this mesh: give the mesh a UV map without overlaps, "
                       "inside the unit square, and make it the active one"
                       % t.get("atlas_reason", "no usable UVs"))
    return out


def read_values(path, expected_count):
    """agmap --dump-values: one value per input vertex; `inf` where no source reaches."""
    values = []
    with open(path, encoding="ascii") as f:
        for line in f:
            line = line.strip()
            if line:
                values.append(float(line))
    if len(values) != expected_count:
        raise ValueError("agmap returned %d values for %d vertices" % (len(values), expected_count))
    return values


def read_curves(path):
    """agmap --curves-json: {"curves": [{"kind", "points", "values", "closed", ...}]}.
    Returns {kind: [(points, values, closed), ...]}."""
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    by_kind = {}
    for c in doc.get("curves", []):
        by_kind.setdefault(c["kind"], []).append((c["points"], c.get("values", []), bool(c.get("closed"))))
    return by_kind


def parse_progress(line):
    """'agmap: [ 42%] solve' -> (0.42, 'solve'); anything else -> None."""
    m = PROGRESS_LINE.match(line.strip())
    if not m:
        return None
    return int(m.group(1)) / 100.0, m.group(2)


def colour_of(value, lo, hi):
    """A perceptual colour (viridis, by its published polynomial fit) for a value in [lo, hi];
    unreached vertices are grey."""
    if not math.isfinite(value) or hi <= lo:
        return (0.5, 0.5, 0.5, 1.0)
    t = min(1.0, max(0.0, (value - lo) / (hi - lo)))
    c0 = (0.2777273272234177, 0.005407344544966578, 0.3340998053353061)
    c1 = (0.1050930431085774, 1.404613529898575, 1.384590162594685)
    c2 = (-0.3308618287255563, 0.214847559468213, 0.09509516302823659)
    c3 = (-4.634230498983486, -5.799100973351585, -19.33244095627987)
    c4 = (6.228269936347081, 14.17993336680509, 56.69055260068105)
    c5 = (4.776384997670288, -13.74514537774601, -65.35303263337234)
    c6 = (-5.435455855934631, 4.645852612178535, 26.3124352495832)
    rgb = []
    for k in range(3):
        v = c0[k] + t * (c1[k] + t * (c2[k] + t * (c3[k] + t * (c4[k] + t * (c5[k] + t * c6[k])))))
        rgb.append(min(1.0, max(0.0, v)))
    return (rgb[0], rgb[1], rgb[2], 1.0)
