"""tessa.remesh_isotropic: the active mesh remeshed into near-equilateral triangles.

The engine is _tessa.remesh_isotropic: a restricted centroidal Voronoi tessellation of the surface
(Lloyd, then L-BFGS iterations), whose restricted Delaunay triangulation is the new mesh, with
boundaries and creases (faces bending more than the feature angle, and optionally the edges marked
sharp) kept as lines of vertices.

What is remeshed depends on where the result goes:

- New Object: the mesh as the viewport shows it (modifiers applied), into a new object at the same
  place, in the same collections, with the same material slots and no modifiers.
- otherwise the object's own mesh data, which the result replaces in one undoable step. The object
  keeps its modifiers (they act on the new mesh, as after Blender's own remeshers), transform,
  material slots and vertex group names.

The input's data is carried over, interpolated at the closest point of the input
(_tessa.transfer_attributes):

- every UV map, corner by corner, each new triangle taking its corners from one UV island, so that
  no triangle spans a seam;
- the color attributes and every other float attribute (FLOAT, FLOAT2, FLOAT_VECTOR, colors) of the
  point and face-corner domains, with the active and render colors;
- the vertex groups, as per-vertex weights, written back as vertex groups of the same names, in
  the same order, with their locks and the active group;
- the materials: the material slots, and per new face the material index and smooth shading of
  the input face closest to its centre.

Edge and face attributes, shape keys, custom normals and Tessa's quality colors (which describe the
old triangles) are not carried over.

Density: with a vertex group as density_group, a vertex of weight w gets the native density
(1 + 3w)^4, and the edge length scales with density^(-1/4), so edges are up to 4 times shorter
where w = 1 than where w = 0, for the same total vertex count.

The result's report (its quality against the input, the time per phase, what was carried over) is
kept in the object's ``tessa_remesh`` and shown in the Remesh panel.
"""

import contextlib
import dataclasses
import time

import bpy
import numpy as np

from .. import jobs, meshio, native, properties
from .quality import COLOR_ATTRIBUTE

# Attribute types interpolated onto the result, in the point and face-corner domains.
_CARRIED_TYPES = {"FLOAT", "FLOAT2", "FLOAT_VECTOR", "FLOAT_COLOR", "BYTE_COLOR"}
_CARRIED_DOMAINS = {"POINT", "CORNER"}
# Blender's own data in mesh.attributes ("position" in 4.x), and Tessa's quality colors.
_NOT_CARRIED = {"position", COLOR_ATTRIBUTE}


def density_of_weights(weights):
    """The native per-vertex density of vertex group weights in [0, 1]: (1 + 3w)^4, so that edges are
    up to 4 times shorter where w = 1 (edge length ∝ density^(-1/4))."""
    return (1.0 + 3.0 * np.clip(weights, 0.0, 1.0)) ** 4


@dataclasses.dataclass
class Layer:
    """One attribute carried over: a UV map, a generic attribute or a vertex group."""

    kind: str       # "uv_map", "attribute" or "vertex_group"
    name: str
    domain: str     # POINT or CORNER
    data_type: str  # the attribute type (FLOAT2 for UV maps, FLOAT for vertex groups)
    columns: int    # values per element


@dataclasses.dataclass
class RemeshInputs:
    engine: str                     # the _tessa function that remeshes
    object_name: str
    new_object: bool
    V: np.ndarray
    F: np.ndarray
    options: dict                   # keyword arguments of the engine
    vertex_layers: list             # Layer per column group of vertex_values
    vertex_values: np.ndarray       # (n, columns) or None
    corner_layers: list             # (Layer, (3m, columns) values per triangle corner)
    face_values: np.ndarray         # (3m, 2) material index and smooth flag per triangle corner
    active_colors: tuple            # (active color name, render color name)
    active_uv_maps: tuple           # (active UV map name, render UV map name)
    auto_smooth: tuple              # (use_auto_smooth, auto_smooth_angle), or None (Blender 4.1+)
    vertex_group_state: list        # (name, lock_weight) per vertex group, in order
    active_vertex_group: int
    has_shape_keys: bool
    reference: str                  # what was remeshed, for the report
    seconds: list                   # (phase, seconds) measured so far


@dataclasses.dataclass
class RemeshResult:
    V: np.ndarray
    F: np.ndarray
    report: dict
    vertex_values: np.ndarray
    corner_values: list
    face_values: np.ndarray
    seconds: list


def _carried_attributes(mesh):
    uv_maps = {uv.name for uv in mesh.uv_layers}
    return [Layer("attribute", a.name, a.domain, a.data_type, meshio.attribute_components(a.data_type))
            for a in mesh.attributes
            if a.domain in _CARRIED_DOMAINS and a.data_type in _CARRIED_TYPES and not a.name.startswith(".")
            and a.name not in uv_maps and a.name not in _NOT_CARRIED]


def _uv_names(mesh):
    active = mesh.uv_layers.active
    render = next((uv for uv in mesh.uv_layers if uv.active_render), None)
    return (active.name if active else "", render.name if render else "")


def _summary(layers):
    """What was carried over, as the panel says it: "2 UV maps, 1 color attribute, 3 vertex groups"."""
    def kind(layer):
        if layer.kind == "attribute":
            return "color attribute" if layer.data_type in ("FLOAT_COLOR", "BYTE_COLOR") else "attribute"
        return {"uv_map": "UV map", "vertex_group": "vertex group"}[layer.kind]
    kinds = [kind(layer) for layer in layers]
    counts = [(kinds.count(k), k) for k in ("UV map", "color attribute", "attribute", "vertex group") if k in kinds]
    return ", ".join("%d %s%s" % (n, k, "s" if n > 1 else "") for n, k in counts) or "nothing"


def _object_mesh(obj, depsgraph, evaluated):
    """The evaluated mesh of obj (modifiers applied) or its own mesh data, as a context manager."""
    return meshio.evaluated_mesh(obj, depsgraph) if evaluated else contextlib.nullcontext(obj.data)


def fan_triangles(corners, polygon_sizes):
    """The polygons (corner_vertices, polygon_sizes) split into fans of triangles: (F (t, 3), the
    polygon of each triangle, and for each polygon corner one triangle corner (3t + k) at its vertex)."""
    polygon_sizes = np.asarray(polygon_sizes, dtype=np.int64)
    loop_start = np.cumsum(polygon_sizes) - polygon_sizes
    per_polygon = polygon_sizes - 2
    polygon_of = np.repeat(np.arange(len(polygon_sizes)), per_polygon)
    step = np.arange(len(polygon_of)) - np.repeat(np.cumsum(per_polygon) - per_polygon, per_polygon) + 1
    start = loop_start[polygon_of]
    loops = np.stack([start, start + step, start + step + 1], axis=1)
    corner_of_loop = np.empty(len(corners), dtype=np.int64)
    corner_of_loop[loops.ravel()] = np.arange(loops.size)
    return np.asarray(corners)[loops].astype(np.int32), polygon_of, corner_of_loop


class RemeshOperator(jobs.JobOperator):
    """What the remesh operators share: the target, features, density, attribute transfer and the
    result's placement; `engine` names the _tessa function they run."""

    bl_options = {"REGISTER", "UNDO"}
    job_label = "Tessa remesh"
    engine = "remesh_isotropic"

    vertices: bpy.props.IntProperty(
        name="Vertices", default=5000, min=4, max=200_000_000, soft_max=1_000_000,
        description="Vertex count of the result (used when Edge Length is 0)")
    edge_length: bpy.props.FloatProperty(
        name="Edge Length", default=0.0, min=0.0, subtype="DISTANCE", precision=4,
        description="Target edge length in the object's own units; 0 uses the vertex count instead")
    lloyd: bpy.props.IntProperty(
        name="Lloyd Iterations", default=5, min=0, soft_max=100,
        description="Lloyd relaxation steps, before the L-BFGS iterations")
    lbfgs: bpy.props.IntProperty(
        name="L-BFGS Iterations", default=30, min=0, soft_max=200,
        description="Quasi-Newton iterations on the CVT energy (more: more regular triangles)")
    adaptivity: bpy.props.FloatProperty(
        name="Adaptivity", default=0.0, min=0.0, max=1.0, subtype="FACTOR",
        description="0: uniform triangles; up to 1: smaller triangles where the surface bends")
    feature_angle: bpy.props.FloatProperty(
        name="Feature Angle", default=45.0, min=0.0, max=180.0, precision=1, step=100,
        description="In degrees: edges whose faces bend more are creases, kept as lines of vertices "
                    "(180 turns crease detection off)")
    seed: bpy.props.IntProperty(
        name="Seed", default=1, min=0, description="Random seed of the initial sampling")
    density_group: bpy.props.StringProperty(
        name="Density Group",
        description="Vertex group whose weight makes triangles smaller: edges up to 4 times shorter "
                    "where the weight is 1 (density (1 + 3·weight)^4); empty for no density")
    new_object: bpy.props.BoolProperty(
        name="New Object", default=False,
        description="Put the result (of the mesh with its modifiers applied) into a new object next to "
                    "the original, instead of replacing the object's mesh data (its modifiers then act "
                    "on the new mesh)")
    preserve_boundary: bpy.props.BoolProperty(
        name="Preserve Boundary", default=True, description="Keep the boundary loops exactly")
    use_sharp_edges: bpy.props.BoolProperty(
        name="Sharp Edges", default=True, description="Keep the edges marked sharp as creases too")
    fit: bpy.props.BoolProperty(
        name="Fit Surface", default=True,
        description="Move the vertices slightly off the surface so that the result lies on both sides of "
                    "it, not inside its convex parts: nearer to the original. Off: vertices on the surface")

    def topology_advice(self):
        return "ask for more vertices"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        column = layout.column()
        column.prop(self, "vertices")
        column.prop(self, "edge_length")
        column.prop(self, "adaptivity")
        obj = context.active_object
        if obj is not None and obj.type == "MESH":
            column.prop_search(self, "density_group", obj, "vertex_groups")
        column.prop(self, "feature_angle")
        column.prop(self, "use_sharp_edges")
        column.prop(self, "preserve_boundary")
        column.prop(self, "fit")
        column = layout.column()
        column.prop(self, "lloyd")
        column.prop(self, "lbfgs")
        column.prop(self, "seed")
        layout.prop(self, "new_object")

    def engine_options(self, obj, mesh, triangle_polygons):
        """Keyword arguments of the engine beyond those all remeshers take, read from the object's
        mesh as remeshed (triangle_polygons: the polygon of each of its triangles)."""
        return {}

    def gather(self, context):
        start = time.perf_counter()
        obj = context.active_object
        if obj.library is not None:
            raise native.InputError("'%s' is linked from a library; make it local first" % obj.name)
        if not self.new_object and obj.data.library is not None:
            raise native.InputError("the mesh of '%s' is linked from a library; remesh into a new object "
                                    "or make it local" % obj.name)
        if self.density_group and obj.vertex_groups.get(self.density_group) is None:
            raise native.InputError("'%s' has no vertex group named '%s' (the density group)"
                                    % (obj.name, self.density_group))
        group_names = [group.name for group in obj.vertex_groups]
        weights = (meshio.vertex_group_weights(context, obj, group_names, evaluated=self.new_object)
                   if group_names else np.zeros((0, 0)))
        depsgraph = context.evaluated_depsgraph_get()
        with _object_mesh(obj, depsgraph, self.new_object) as mesh:
            V = meshio.vertex_positions(mesh)
            F, triangle_polygons, corners = meshio.loop_triangles_with_corners(mesh)
            corners = corners.ravel()
            sharp = meshio.sharp_edges(mesh) if self.use_sharp_edges else np.zeros((0, 2), np.int32)
            corner_layers = [(Layer("uv_map", uv.name, "CORNER", "FLOAT2", 2),
                              meshio.read_uv_map(mesh, uv.name)[corners].astype(np.float64))
                             for uv in mesh.uv_layers]
            vertex_layers, vertex_columns = [], []
            for layer in _carried_attributes(mesh):
                values = meshio.read_attribute(mesh, layer.name).astype(np.float64)
                if layer.domain == "CORNER":
                    corner_layers.append((layer, values[corners]))
                else:
                    vertex_layers.append(layer)
                    vertex_columns.append(values.reshape(len(V), -1))
            per_triangle = np.stack([meshio.polygon_values(mesh, "material_index")[triangle_polygons],
                                     meshio.polygon_values(mesh, "use_smooth")[triangle_polygons]], axis=1)
            active_colors = (mesh.color_attributes.active_color_name,
                             getattr(mesh.color_attributes, "default_color_name", ""))
            active_uv_maps = _uv_names(mesh)
            auto_smooth = ((mesh.use_auto_smooth, mesh.auto_smooth_angle)
                           if hasattr(mesh, "use_auto_smooth") else None)
            has_shape_keys = not self.new_object and mesh.shape_keys is not None
            engine_options = self.engine_options(obj, mesh, triangle_polygons)
        if len(weights) not in (0, len(V)):
            raise native.InputError("the vertex groups of '%s' do not match its %d vertices" % (obj.name, len(V)))
        vertex_layers += [Layer("vertex_group", name, "POINT", "FLOAT", 1) for name in group_names]
        if group_names:
            vertex_columns.append(weights)
        density = None
        if self.density_group:
            density = density_of_weights(weights[:, group_names.index(self.density_group)])
        options = dict(vertices=0 if self.edge_length > 0 else self.vertices, edge_length=self.edge_length,
                       lloyd=self.lloyd, lbfgs=self.lbfgs, adaptivity=self.adaptivity,
                       feature_angle=self.feature_angle, seed=self.seed,
                       preserve_boundary=self.preserve_boundary, fit=self.fit, weights=density,
                       sharp_edges=sharp if len(sharp) else None, **engine_options)
        return RemeshInputs(
            engine=self.engine, object_name=obj.name, new_object=self.new_object, V=V, F=F, options=options,
            vertex_layers=vertex_layers,
            vertex_values=np.concatenate(vertex_columns, axis=1) if vertex_columns else None,
            corner_layers=corner_layers,
            face_values=np.repeat(per_triangle.astype(np.float64), 3, axis=0),
            active_colors=active_colors, active_uv_maps=active_uv_maps, auto_smooth=auto_smooth,
            vertex_group_state=[(g.name, g.lock_weight) for g in obj.vertex_groups],
            active_vertex_group=obj.vertex_groups.active_index, has_shape_keys=has_shape_keys,
            reference=obj.name if self.new_object else "%s (before)" % obj.name,
            seconds=[("read input", time.perf_counter() - start)])

    @staticmethod
    def compute(inputs, progress):
        tessa = native.module()
        start = time.perf_counter()
        V, faces, report = getattr(tessa, inputs.engine)(inputs.V, inputs.F, **inputs.options, progress=progress)
        # Quad-dominant results come as polygons; values are carried over to their triangles.
        polygons = faces if isinstance(faces, tuple) else None
        F = fan_triangles(*polygons)[0] if polygons else faces
        remesh_seconds = time.perf_counter() - start
        native_phases = list(report.pop("seconds").items())
        seconds = inputs.seconds + native_phases
        seconds.append(("quality report", max(0.0, remesh_seconds - sum(s for _, s in native_phases))))

        # The transfers report on Progresses of their own (each from 0 to 1) that stop with the job's.
        def transfer(**values):
            part = tessa.Progress(lambda _fraction: not progress.cancelled)
            return tessa.transfer_attributes(inputs.V, inputs.F, V, F, progress=part, **values)

        start = time.perf_counter()
        vertex_values = None
        if inputs.vertex_values is not None:
            vertex_values = transfer(vertex_values=inputs.vertex_values)[0]
        # One transfer per corner layer: each has its own islands (seams).
        corner_values = [transfer(corner_values=values)[1] for _, values in inputs.corner_layers]
        face_values = inputs.face_values
        if (face_values != face_values[0]).any():
            face_values = transfer(corner_values=face_values)[1]
        else:
            face_values = np.broadcast_to(face_values[0], (3 * len(F), face_values.shape[1]))
        face_values = face_values[::3]
        if polygons:
            _, polygon_of, corner_of_loop = fan_triangles(*polygons)
            corner_values = [values[corner_of_loop] for values in corner_values]
            first_triangle = np.flatnonzero(np.r_[True, polygon_of[1:] != polygon_of[:-1]])
            face_values, F = face_values[first_triangle], polygons
        seconds.append(("attributes", time.perf_counter() - start))
        if progress.cancelled:
            raise native.Cancelled()
        return RemeshResult(V, F, report, vertex_values, corner_values, face_values, seconds)

    def apply(self, context, inputs, result):
        start = time.perf_counter()
        obj = bpy.data.objects[inputs.object_name]
        mesh = meshio.new_mesh(obj.data.name, result.V, result.F)
        try:
            self._fill_mesh(context, obj, mesh, inputs, result)
        except Exception:
            bpy.data.meshes.remove(mesh)
            raise
        # Everything that can fail is done: now the scene changes, in one step.
        target = self._new_object(context, obj, mesh) if inputs.new_object else self._replace_mesh(obj, mesh)
        seconds = result.seconds + [("write mesh", time.perf_counter() - start)]
        self._store_report(target, inputs, result, seconds)
        report = result.report
        self.report({"INFO"}, "'%s': %s vertices, %s triangles, Q mean %.3f, min angle %.1f°, Hausdorff %s, "
                    "in %.1f s (%s)" % (
                        target.name, format(report["vertices"], ","), format(report["faces"], ","),
                        report["q_mean"], report["min_angle_deg"],
                        "-" if report["hausdorff_pct_diag"] is None else "%.3g %%" % report["hausdorff_pct_diag"],
                        sum(s for _, s in seconds), ", ".join("%s %.2f" % phase for phase in seconds)))
        if inputs.has_shape_keys:
            self.report({"WARNING"}, "The shape keys of '%s' were not carried over" % obj.name)
        if not report.get("topology_kept", True):
            self.report({"WARNING"}, "The result's topology differs from '%s': %s" % (obj.name, self.topology_advice()))
        elif report.get("refinements", 0):
            self.report({"WARNING"}, "%s vertices were needed to keep the topology of '%s'"
                        % (format(report["vertices"], ","), obj.name))

    def _fill_mesh(self, context, obj, mesh, inputs, result):
        """Writes the carried-over data into the new mesh (not yet used by any object)."""
        for (layer, _), values in zip(inputs.corner_layers, result.corner_values):
            if layer.kind == "uv_map":
                meshio.write_uv_map(mesh, layer.name, values)
            else:
                meshio.write_attribute(mesh, layer.name, values, layer.domain, layer.data_type)
        active_uv, render_uv = inputs.active_uv_maps
        for uv in mesh.uv_layers:
            uv.active = uv.name == active_uv
            uv.active_render = uv.name == render_uv
        column = 0
        groups = []
        for layer in inputs.vertex_layers:
            values = result.vertex_values[:, column:column + layer.columns]
            column += layer.columns
            if layer.kind == "vertex_group":
                groups.append((layer.name, values[:, 0]))
            else:
                meshio.write_attribute(mesh, layer.name, values, layer.domain, layer.data_type)
        active_color, render_color = inputs.active_colors
        if mesh.color_attributes.get(active_color) is not None:
            mesh.color_attributes.active_color_name = active_color
        if render_color and mesh.color_attributes.get(render_color) is not None:
            mesh.color_attributes.default_color_name = render_color

        for material in obj.data.materials:
            mesh.materials.append(material)
        material_index = np.rint(result.face_values[:, 0]).astype(np.int32)
        meshio.write_polygon_values(mesh, "material_index", np.clip(material_index, 0, max(0, len(mesh.materials) - 1)))
        meshio.write_polygon_values(mesh, "use_smooth", result.face_values[:, 1] > 0.5)
        if inputs.auto_smooth is not None:
            mesh.use_auto_smooth, mesh.auto_smooth_angle = inputs.auto_smooth
        if groups:
            self._write_vertex_groups(context, mesh, groups, inputs)

    @staticmethod
    def _write_vertex_groups(context, mesh, groups, inputs):
        # Vertex groups are written through an object; their names stay with the mesh (Blender 3.0+).
        holder = bpy.data.objects.new(".tessa_remesh", mesh)
        try:
            context.scene.collection.objects.link(holder)
            for name, weights in groups:
                meshio.write_vertex_group(context, holder, name, weights)
            for name, locked in inputs.vertex_group_state:
                holder.vertex_groups[name].lock_weight = locked
            holder.vertex_groups.active_index = inputs.active_vertex_group
        finally:
            bpy.data.objects.remove(holder)

    @staticmethod
    def _new_object(context, obj, mesh):
        target = bpy.data.objects.new("%s remeshed" % obj.name, mesh)
        target.parent = obj.parent
        for prop in ("parent_type", "parent_bone", "parent_vertices", "rotation_mode"):
            setattr(target, prop, getattr(obj, prop))
        target.matrix_parent_inverse = obj.matrix_parent_inverse.copy()
        target.matrix_basis = obj.matrix_basis.copy()
        for slot, source in zip(target.material_slots, obj.material_slots):
            if source.link == "OBJECT":
                slot.link = "OBJECT"
                slot.material = source.material
        for collection in obj.users_collection:
            collection.objects.link(target)
        if not target.users_collection:
            context.scene.collection.objects.link(target)
        for other in context.view_layer.objects:
            other.select_set(False)
        if target.name in context.view_layer.objects:
            target.select_set(True)
            context.view_layer.objects.active = target
        return target

    @staticmethod
    def _replace_mesh(obj, mesh):
        old = obj.data
        name = old.name
        obj.data = mesh
        if old.users == 0:
            bpy.data.meshes.remove(old)
            mesh.name = name
        obj.tessa_quality.valid = False  # it described the old triangles
        return obj

    @staticmethod
    def _store_report(target, inputs, result, seconds):
        properties.store_report(target, result.report, inputs.reference, group="tessa_remesh", seconds=seconds)
        stored = target.tessa_remesh
        stored.feature_vertices = result.report.get("feature_vertices", 0)
        stored.carried_over = _summary(inputs.vertex_layers + [layer for layer, _ in inputs.corner_layers])


class TESSA_OT_remesh_isotropic(RemeshOperator, bpy.types.Operator):
    """Remesh the active mesh into near-equilateral triangles (centroidal Voronoi tessellation), \
keeping its shape, topology, boundaries, creases, UV maps, colors, vertex groups and materials"""

    bl_idname = "tessa.remesh_isotropic"
    bl_label = "Isotropic Remesh"
