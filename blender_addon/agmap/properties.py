"""The settings the panel shows and the operator takes: one definition for both, with the ranges
and defaults of agmap's own option table (`agmap manifest-schema`), so the addon never keeps a copy
that drifts from the binary it runs. Without a binary the options have no ranges and the panel
shows where agmap was looked for instead of them."""

import bpy

METRIC_LABELS = {
    "euclidean": ("Euclidean", "Isotropic geodesic distance"),
    "l1": ("L1", "The L1 metric in a tangent frame (validation)"),
    "curvature": ("Curvature", "Fast along low normal curvature (f1, eq. 7)"),
    "curvature-variation": ("Curvature variation", "Fast along constant curvature (f2, eq. 9)"),
}
SOURCES = [
    ("SELECTED", "Selected vertices", "The vertices selected in Edit Mode"),
    ("GROUP", "Vertex group", "The vertices of a vertex group (weight above 0.5)"),
    ("CURSOR", "3D cursor", "The vertex nearest to the 3D cursor"),
]
STRENGTH = [
    ("DEFAULT", "agmap's default", "agmap chooses B for its default anisotropy ratio"),
    ("ANISOTROPY", "Anisotropy", "Choose B so that the speed's anisotropy ratio reaches this"),
    ("B", "B", "Give the dimensionless B yourself"),
]

# Panel setting -> agmap option whose range, default and help it takes.
OPTION_OF = {
    "metric": "metric", "b": "B", "anisotropy": "anisotropy", "isocontours": "isocontours",
    "paths": "paths", "offsets": "offsets", "medial_axis": "medial-axis", "ridges": "ridges",
    "valleys": "valleys", "texture_size": "texture-size", "source_per_part": "source-per-part",
}


def _ranged(kind, specs, setting, name, fallback, **extra):
    spec = specs.get(OPTION_OF[setting], {})
    kw = dict(name=name, description=spec.get("description") or name, **extra)
    default = spec.get("default")
    if kind is bpy.props.BoolProperty:
        kw["default"] = bool(default) if default is not None else fallback
        return kind(**kw)
    cast = int if kind is bpy.props.IntProperty else float
    lo, hi = spec.get("min"), spec.get("max")
    if lo is not None:
        kw["min"] = cast(lo)
    if hi is not None:
        kw["max"] = cast(min(hi, 2 ** 31 - 1) if cast is int else hi)
    if default is None:
        default = fallback if lo is None else max(fallback, lo)
    kw["default"] = cast(default)
    return kind(**kw)


def settings_annotations(specs=None):
    """The properties shared by the scene settings and the operator; specs from
    exchange.option_specs(agmap's manifest schema), or {} without a binary."""
    specs = specs or {}
    metric = specs.get("metric", {})
    choices = metric.get("choices") or ["curvature"]
    items = [(c,) + METRIC_LABELS.get(c, (c, c)) for c in choices]
    default_metric = metric.get("default") if metric.get("default") in choices else choices[0]
    P = bpy.props
    out = {
        "metric": P.EnumProperty(name="Speed", items=items, default=default_metric),
        "strength": P.EnumProperty(name="Anisotropy", items=STRENGTH, default="DEFAULT"),
        # B has no default in agmap (it is derived from the anisotropy ratio): 1 is where to start.
        "b": _ranged(P.FloatProperty, specs, "b", "B", 1.0),
        "anisotropy": _ranged(P.FloatProperty, specs, "anisotropy", "Anisotropy", 1.0),
        "sources": P.EnumProperty(name="Sources", items=SOURCES, default="SELECTED"),
        "vertex_group": P.StringProperty(name="Vertex group", default=""),
        "apply_modifiers": P.BoolProperty(name="Apply modifiers", default=False),
        "isocontours": _ranged(P.IntProperty, specs, "isocontours", "Isocontours", 0),
        "paths": _ranged(P.IntProperty, specs, "paths", "Paths", 0),
        "offsets": _ranged(P.IntProperty, specs, "offsets", "Offset curves", 0),
        "medial_axis": _ranged(P.BoolProperty, specs, "medial_axis", "Medial axis", False),
        "ridges": _ranged(P.BoolProperty, specs, "ridges", "Ridges", False),
        "valleys": _ranged(P.BoolProperty, specs, "valleys", "Valleys", False),
        "texture": P.BoolProperty(name="Texture", description="Bake the map into a texture", default=False),
        "texture_size": _ranged(P.IntProperty, specs, "texture_size", "Texture size", 16),
    }
    if "source-per-part" in specs:
        out["source_per_part"] = _ranged(P.BoolProperty, specs, "source_per_part", "Source on every part", False)
    return out


def setting_names(specs=None):
    return tuple(settings_annotations(specs).keys())


def make_settings_class(specs):
    return type("AgmapSettings", (bpy.types.PropertyGroup,), {"__annotations__": settings_annotations(specs)})
