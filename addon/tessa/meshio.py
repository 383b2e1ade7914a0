"""Mesh buffers between Blender and numpy, in bulk.

Every transfer is one ``foreach_get`` / ``foreach_set`` on a numpy array of exactly the type Blender
stores (float32 coordinates, unsigned 32-bit indices, bool flags), which Blender copies as one block,
so a million-vertex mesh moves in milliseconds and nothing loops over vertices in Python. What
goes to ``_tessa`` comes out as float64 positions (n×3) and int32 indices (m×3), in the object's
own space.

Reading, usually from the evaluated object (modifiers, shape keys and the like applied)::

    with meshio.evaluated_mesh(obj, depsgraph) as mesh:
        V = meshio.vertex_positions(mesh)                 # (n, 3) float64
        F, triangle_polygons = meshio.loop_triangles(mesh)  # (m, 3) int32, (m,) int32
        sharp = meshio.sharp_edges(mesh)                  # (k, 2) int32 vertex pairs
        uv = meshio.read_uv_map(mesh)                     # (corners, 2) float32
        color = meshio.read_attribute(mesh, "Col")        # (corners or points, 4) float32

or all at once, ``meshio.read_triangles(obj, depsgraph)`` → TriangleMesh(V, F, triangle_polygons,
polygon_count). Vertex groups need their own evaluation: ``vertex_group_weights``.

Writing: ``new_mesh(name, V, faces)`` builds a new, validated mesh datablock from triangles, quads
or mixed polygons, with its edges computed by the native engine; ``write_attribute``,
``write_uv_map``, ``write_polygon_values``, ``mark_sharp_edges`` and ``write_vertex_group`` add data
to a mesh. Per-triangle values map to polygons with ``polygon_minimum``, and per-polygon values to
face corners with ``corner_polygons``; ``triangle_corners`` gives the face corner of each corner of
the triangles, to read corner values (UV maps, corner colors) per triangle corner
(``loop_triangles_with_corners`` gives both at once).

Errors in what callers pass (shapes, indices, names) raise tessa.InputError, before anything is
created or changed.
"""

import contextlib
import dataclasses

import bpy
import numpy as np

from . import native
from .native import InputError

# Per attribute type: the foreach property of its values, their number of components and type.
_ATTRIBUTE_LAYOUT = {
    "FLOAT": ("value", 1, np.float32),
    "INT": ("value", 1, np.int32),
    "INT8": ("value", 1, np.int8),
    "BOOLEAN": ("value", 1, bool),
    "FLOAT_VECTOR": ("vector", 3, np.float32),
    "FLOAT2": ("vector", 2, np.float32),
    "FLOAT_COLOR": ("color", 4, np.float32),
    "BYTE_COLOR": ("color", 4, np.float32),
}


def _item_type(collection):
    """The RNA type of the collection's items, also when it is empty (mesh.edges → MeshEdge); None
    when Blender cannot say (the data of an empty attribute, whose readers give the type)."""
    if len(collection):
        return collection[0].bl_rna
    owner_path, _, name = collection.path_from_id().rpartition(".")
    try:
        owner = collection.id_data.path_resolve(owner_path) if owner_path else collection.id_data
    except ValueError:
        return None
    return owner.bl_rna.properties[name].fixed_type


def _buffer_dtype(collection, prop):
    """The numpy type Blender copies as one block for this property.

    foreach_get/foreach_set copy memory directly only when the buffer's type matches the property
    exactly, signedness included (mesh indices are unsigned); any other type is converted value by
    value, 10 to 50 times slower.
    """
    item = _item_type(collection)
    if item is None:
        return np.float32
    rna = item.properties[prop]
    if rna.type == "INT":
        return np.uint32 if rna.subtype == "UNSIGNED" else np.int32
    return bool if rna.type == "BOOLEAN" else np.float32


def _read(collection, prop, components=1, dtype=None):
    """(len, components) array (or (len,) for one component) of prop over the collection; indices
    come out as int32."""
    flat = np.empty(len(collection) * components, dtype=dtype or _buffer_dtype(collection, prop))
    collection.foreach_get(prop, flat)
    if flat.dtype == np.uint32:
        flat = flat.view(np.int32)  # indices are below 2^31
    return flat.reshape(-1, components) if components > 1 else flat


def _write(collection, prop, values, dtype=None):
    values = np.ascontiguousarray(values, dtype=dtype or _buffer_dtype(collection, prop))
    collection.foreach_set(prop, values.ravel())


@dataclasses.dataclass
class TriangleMesh:
    """A mesh as _tessa takes it, plus where each triangle came from in Blender's polygons."""

    V: np.ndarray                  # (n, 3) float64 vertex positions, object space
    F: np.ndarray                  # (m, 3) int32 triangles
    triangle_polygons: np.ndarray  # (m,) int32: the polygon each triangle belongs to
    polygon_count: int


@contextlib.contextmanager
def evaluated_mesh(obj, depsgraph):
    """The mesh of obj as the depsgraph evaluates it (modifiers applied), valid inside the block.

    For a mesh object outside Edit Mode this is the depsgraph's own result, read without a copy
    (do not change it); other objects with geometry (curves, text, a mesh in Edit Mode) are
    converted to a temporary mesh, freed on exit.
    """
    obj_eval = obj.evaluated_get(depsgraph)
    if obj.type == "MESH" and obj.mode != "EDIT":
        yield obj_eval.data
        return
    mesh = obj_eval.to_mesh()
    if mesh is None:
        raise InputError("'%s' has no geometry" % obj.name)
    try:
        yield mesh
    finally:
        obj_eval.to_mesh_clear()


def vertex_positions(mesh):
    """(n, 3) float64 positions of the mesh's vertices, in object space."""
    return _read(mesh.vertices, "co", 3).astype(np.float64)


def _canonical_order(F, vertex_count):
    """How to list triangles F canonically: per triangle, its corners from the smallest vertex index
    on (orientation kept), as take_along_axis indices; then the order of the turned triangles,
    sorted by their vertices. Blender lists loop triangles in an order that can change from one
    session to the next (a UV sphere's does), and every result must depend on the surface alone."""
    turn = (np.argmin(F, axis=1)[:, None] + np.arange(3, dtype=np.int32)) % 3
    G = np.take_along_axis(F, turn, axis=1)
    # Sorted on the first two vertices, unique in a manifold, consistently oriented mesh; on all
    # three (several times slower) where they are not.
    key = G[:, 0].astype(np.int64) * max(1, vertex_count) + G[:, 1]
    order = np.argsort(key, kind="stable")
    ordered = key[order]
    if (ordered[1:] == ordered[:-1]).any():
        order = np.lexsort(G.T[::-1])
    return turn, order


def _canonical_loop_triangles(mesh, with_corners):
    """(F, triangle_polygons, corners or None) of the loop triangles, in the canonical order."""
    if hasattr(mesh, "calc_loop_triangles"):
        mesh.calc_loop_triangles()
    triangles = mesh.loop_triangles
    F = _read(triangles, "vertices", 3)
    turn, order = _canonical_order(F, len(mesh.vertices))
    corners = np.take_along_axis(_read(triangles, "loops", 3), turn, axis=1)[order] if with_corners else None
    return np.take_along_axis(F, turn, axis=1)[order], _read(triangles, "polygon_index")[order], corners


def loop_triangles(mesh):
    """The mesh's triangulation as Blender draws it, in a canonical order (the same for the same
    mesh in any session): (F (m, 3) int32, triangle_polygons (m,) int32)."""
    return _canonical_loop_triangles(mesh, False)[:2]


def triangle_corners(mesh):
    """(m, 3) int32: the face corner (loop) of each corner of the triangles of loop_triangles(mesh),
    so that values[triangle_corners(mesh)] gives corner values (UV maps, corner colors) per triangle
    corner."""
    return _canonical_loop_triangles(mesh, True)[2]


def loop_triangles_with_corners(mesh):
    """loop_triangles(mesh) and triangle_corners(mesh) from one read and one sort: (F,
    triangle_polygons, corners)."""
    return _canonical_loop_triangles(mesh, True)


def read_triangles(obj, depsgraph):
    """The evaluated mesh of obj as a TriangleMesh (object space)."""
    with evaluated_mesh(obj, depsgraph) as mesh:
        F, triangle_polygons = loop_triangles(mesh)
        return TriangleMesh(vertex_positions(mesh), F, triangle_polygons, len(mesh.polygons))


def polygon_corners(mesh):
    """(loop_start, loop_total): int32 arrays giving each polygon's first corner and corner count."""
    return _read(mesh.polygons, "loop_start"), _read(mesh.polygons, "loop_total")


def polygon_values(mesh, prop):
    """(polygons,) array of a per-polygon property: "material_index" (int32), "use_smooth" (bool)."""
    return _read(mesh.polygons, prop)


def write_polygon_values(mesh, prop, values):
    """Sets a per-polygon property ("material_index", "use_smooth") from (polygons,) values."""
    values = np.asarray(values)
    if values.shape != (len(mesh.polygons),):
        raise InputError("'%s' needs %d values, got shape %s" % (prop, len(mesh.polygons), values.shape))
    _write(mesh.polygons, prop, values)


def corner_polygons(mesh):
    """(corners,) int32: the polygon each face corner (loop) belongs to."""
    loop_start, loop_total = polygon_corners(mesh)
    polygon_of = np.empty(len(mesh.loops), dtype=np.int32)
    # Corners of polygon p are loop_start[p] .. loop_start[p] + loop_total[p] - 1.
    polygons = np.repeat(np.arange(len(loop_start), dtype=np.int32), loop_total)
    first = np.repeat(loop_start - np.cumsum(loop_total) + loop_total, loop_total)
    polygon_of[first + np.arange(len(polygons))] = polygons
    return polygon_of


def polygon_minimum(values, triangle_polygons, polygon_count):
    """Per polygon, the minimum of the values of its triangles (NaN for a polygon without any)."""
    order = np.argsort(triangle_polygons, kind="stable")
    sorted_polygons = triangle_polygons[order]
    result = np.full(polygon_count, np.nan)
    if len(order) == 0:
        return result
    starts = np.flatnonzero(np.r_[True, sorted_polygons[1:] != sorted_polygons[:-1]])
    result[sorted_polygons[starts]] = np.minimum.reduceat(np.asarray(values)[order], starts)
    return result


def edge_vertices(mesh):
    """(edges, 2) int32 vertex pairs of the mesh's edges."""
    return _read(mesh.edges, "vertices", 2)


def sharp_edges(mesh):
    """(k, 2) int32 vertex pairs of the edges marked sharp (Edge > Mark Sharp)."""
    return edge_vertices(mesh)[_read(mesh.edges, "use_edge_sharp")]


def _edge_keys(pairs, vertex_count):
    pairs = np.sort(np.asarray(pairs, dtype=np.int64).reshape(-1, 2), axis=1)
    return pairs[:, 0] * vertex_count + pairs[:, 1]


def mark_sharp_edges(mesh, pairs):
    """Marks sharp exactly the edges of mesh given as vertex pairs ((k, 2), either order); returns
    how many of the pairs are edges of the mesh."""
    edges = _edge_keys(edge_vertices(mesh), len(mesh.vertices))
    wanted = _edge_keys(pairs, len(mesh.vertices))
    sharp = np.isin(edges, wanted)
    _write(mesh.edges, "use_edge_sharp", sharp)
    return int(np.count_nonzero(sharp))


def _domain_size(mesh, domain):
    sizes = {"POINT": mesh.vertices, "EDGE": mesh.edges, "FACE": mesh.polygons, "CORNER": mesh.loops}
    if domain not in sizes:
        raise InputError("attribute domain must be one of %s, got %r" % (", ".join(sizes), domain))
    return len(sizes[domain])


def attribute_components(data_type):
    """Values per element of an attribute type: 1 (FLOAT, INT, ...), 2, 3 or 4 (colors)."""
    if data_type not in _ATTRIBUTE_LAYOUT:
        raise InputError("attribute type must be one of %s, got %r" % (", ".join(_ATTRIBUTE_LAYOUT), data_type))
    return _ATTRIBUTE_LAYOUT[data_type][1]


def read_attribute(mesh, name):
    """The attribute `name` (any domain) as a numpy array: (elements,) for FLOAT/INT/INT8/BOOLEAN,
    (elements, 2|3|4) for FLOAT2/FLOAT_VECTOR/colors (linear RGBA floats). UV maps are FLOAT2
    corner attributes in Blender 3.5+; in 3.4 read them with read_uv_map."""
    attribute = mesh.attributes.get(name)
    if attribute is None:
        raise InputError("'%s' has no attribute named '%s'" % (mesh.name, name))
    if attribute.data_type not in _ATTRIBUTE_LAYOUT:
        raise InputError("attribute '%s' has type %s, which Tessa does not read"
                         % (name, attribute.data_type))
    prop, components, dtype = _ATTRIBUTE_LAYOUT[attribute.data_type]
    return _read(attribute.data, prop, components, dtype)


def read_uv_map(mesh, name=None):
    """(corners, 2) float32 UV coordinates of the UV map `name` (default: the active one)."""
    uv_layer = mesh.uv_layers.get(name) if name else mesh.uv_layers.active
    if uv_layer is None:
        raise InputError("'%s' has no UV map%s" % (mesh.name, " named '%s'" % name if name else ""))
    return _read(uv_layer.data, "uv", 2)


def write_uv_map(mesh, name, uv):
    """Creates (or replaces) the UV map `name` on mesh from (corners, 2) UV coordinates."""
    uv = np.asarray(uv)
    if uv.shape != (len(mesh.loops), 2):
        raise InputError("UV map '%s' needs (%d, 2) coordinates, got %s" % (name, len(mesh.loops), uv.shape))
    existing = mesh.uv_layers.get(name)
    if existing is not None:
        mesh.uv_layers.remove(existing)
    uv_layer = mesh.uv_layers.new(name=name, do_init=False)
    _write(uv_layer.data, "uv", uv)
    return uv_layer


def write_attribute(mesh, name, values, domain, data_type):
    """Creates (or replaces) the attribute `name` on mesh and fills it with values, shaped as
    read_attribute returns them. Returns the attribute."""
    if data_type not in _ATTRIBUTE_LAYOUT:
        raise InputError("attribute type must be one of %s, got %r"
                         % (", ".join(_ATTRIBUTE_LAYOUT), data_type))
    prop, components, dtype = _ATTRIBUTE_LAYOUT[data_type]
    count = _domain_size(mesh, domain)
    values = np.asarray(values)
    if values.size != count * components:
        raise InputError("attribute '%s' needs %d × %d values for the %s domain, got %d"
                         % (name, count, components, domain, values.size))
    existing = mesh.attributes.get(name)
    if existing is not None:
        mesh.attributes.remove(existing)
    attribute = mesh.attributes.new(name, data_type, domain)
    _write(attribute.data, prop, values, dtype)
    return attribute


def _face_arrays(faces):
    """(corners, polygon_sizes): corners an (m, k) array when every face has k corners, else the
    flat corner vertex indices; from either form new_mesh takes."""
    if isinstance(faces, tuple):
        corners, polygon_sizes = (np.asarray(a).ravel() for a in faces)
    else:
        corners = np.asarray(faces)
        if corners.ndim != 2:
            raise InputError("faces must be an (m, k) array or a (corner_vertices, polygon_sizes) pair")
        polygon_sizes = np.full(len(corners), corners.shape[1])
    for array in (corners, polygon_sizes):
        if array.size and array.dtype.kind not in "iu":
            raise InputError("faces must hold integers (vertex indices and counts), got %s" % array.dtype)
    return corners, polygon_sizes


def _repeated_vertex(corners):
    """Per row of an (m, k) corner array, whether a vertex appears twice."""
    k = corners.shape[1]
    if k > 4:
        corners = np.sort(corners, axis=1)
        return (corners[:, 1:] == corners[:, :-1]).any(axis=1)
    repeated = np.zeros(len(corners), dtype=bool)
    for i in range(k):
        for j in range(i + 1, k):
            repeated |= corners[:, i] == corners[:, j]
    return repeated


def _check_faces(V, corners, polygon_sizes):
    """InputError for what would make an invalid Blender mesh: a non-finite position, an index out of
    range, a face with fewer than 3 corners or with a vertex twice."""
    if V.ndim != 2 or V.shape[1] != 3:
        raise InputError("V must have shape (n, 3), got %s" % (V.shape,))
    finite = np.isfinite(V).all(axis=1)
    if not finite.all():
        bad = np.flatnonzero(~finite)[0]
        raise InputError("vertex %d has a non-finite coordinate (%s)" % (bad, V[bad]))
    if polygon_sizes.sum() != corners.size:
        raise InputError("polygon sizes add up to %d corners, but %d corner vertices are given"
                         % (polygon_sizes.sum(), corners.size))
    if len(polygon_sizes) == 0:
        return
    if polygon_sizes.min() < 3:
        raise InputError("polygon %d has %d corners; faces need at least 3"
                         % (np.argmin(polygon_sizes), polygon_sizes.min()))
    if corners.min() < 0 or corners.max() >= len(V):
        flat = corners.ravel()
        bad = np.flatnonzero((flat < 0) | (flat >= len(V)))[0]
        raise InputError("face corner %d references vertex %d, but there are %d vertices"
                         % (bad, flat[bad], len(V)))
    if corners.ndim == 2:
        repeated = _repeated_vertex(corners)
    else:
        repeated = np.zeros(len(polygon_sizes), dtype=bool)
        loop_start = np.cumsum(polygon_sizes) - polygon_sizes
        for size in np.unique(polygon_sizes):
            polygons = np.flatnonzero(polygon_sizes == size)
            repeated[polygons] = _repeated_vertex(corners[loop_start[polygons, None] + np.arange(size)])
    if repeated.any():
        raise InputError("polygon %d uses a vertex twice" % np.argmax(repeated))


def new_mesh(name, V, faces, validate=False):
    """A new mesh datablock with vertices V ((n, 3)) and faces, edges derived from the faces.

    faces is either an (m, k) integer array (every face has k corners: triangles, quads) or a pair
    (corner_vertices, polygon_sizes) of flat integer arrays for mixed polygons (quad-dominant
    meshes, n-gons). The input is checked first (finite positions, indices in range, at least 3
    distinct vertices per face) and rejected with InputError before anything is created, which
    leaves nothing for Blender's Mesh.validate() to repair but duplicate faces; validate=True also
    runs it (about 1.5 s per million faces).

    The edges, and each corner's edge, come from _tessa.polygon_edges (parallel, a few times faster
    than Blender's own Mesh.update(calc_edges=True), which hashes them on one thread); without the
    native module (the sample generator runs without it) Blender computes them.
    """
    V = np.asarray(V)
    corners, polygon_sizes = _face_arrays(faces)
    _check_faces(V, corners, polygon_sizes)

    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(V))
    _write(mesh.vertices, "co", V)
    mesh.loops.add(corners.size)
    _write(mesh.loops, "vertex_index", corners)
    mesh.polygons.add(len(polygon_sizes))
    _write(mesh.polygons, "loop_start", np.cumsum(polygon_sizes) - polygon_sizes)
    # Blender 4.0+ derives the sizes from loop_start, and loop_total is read-only there.
    if not bpy.types.MeshPolygon.bl_rna.properties["loop_total"].is_readonly:
        _write(mesh.polygons, "loop_total", polygon_sizes)
    if native.problem:
        mesh.update(calc_edges=True)
    else:
        # int32 (checked above to be in range) is what polygon_edges reads without a copy.
        edges, corner_edges = native.module().polygon_edges(
            corners.ravel().astype(np.int32, copy=False), polygon_sizes.astype(np.int32, copy=False), len(V))
        mesh.edges.add(len(edges))
        _write(mesh.edges, "vertices", edges)
        _write(mesh.loops, "edge_index", corner_edges)
        mesh.update(calc_edges=False)
    if validate:
        mesh.validate(clean_customdata=False)
    return mesh


def _enabled_socket(sockets, name):
    # Nodes with a data type keep one socket per type in Blender 3.x; the active one is enabled.
    return next(s for s in sockets if s.name == name and s.enabled)


def _vertex_group_reader(group_names, attribute_names):
    """A Geometry Nodes tree that copies each vertex group into a float point attribute."""
    tree = bpy.data.node_groups.new(".tessa_vertex_group_reader", "GeometryNodeTree")
    if hasattr(tree, "interface"):  # Blender 4.0+
        tree.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
        tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    else:
        tree.inputs.new("NodeSocketGeometry", "Geometry")
        tree.outputs.new("NodeSocketGeometry", "Geometry")
    geometry = tree.nodes.new("NodeGroupInput").outputs[0]
    for group_name, attribute_name in zip(group_names, attribute_names):
        read = tree.nodes.new("GeometryNodeInputNamedAttribute")
        read.data_type = "FLOAT"
        read.inputs["Name"].default_value = group_name
        store = tree.nodes.new("GeometryNodeStoreNamedAttribute")
        store.data_type = "FLOAT"
        store.domain = "POINT"
        store.inputs["Name"].default_value = attribute_name
        tree.links.new(geometry, store.inputs["Geometry"])
        tree.links.new(_enabled_socket(read.outputs, "Attribute"), _enabled_socket(store.inputs, "Value"))
        geometry = store.outputs["Geometry"]
    tree.links.new(geometry, tree.nodes.new("NodeGroupOutput").inputs[0])
    return tree


def vertex_group_weights(context, obj, group_names, evaluated=True):
    """(n, len(group_names)) float64 weights of the named vertex groups on the evaluated mesh of obj
    (0 where a vertex is not in a group), row i for vertex i of evaluated_mesh(obj, ...); with
    evaluated=False, of obj's own mesh data (before modifiers), row i for vertex i of obj.data.

    Blender keeps weights in per-vertex lists and has no bulk accessor for them, so Geometry Nodes
    copies the groups into float attributes on a temporary copy of the evaluated mesh, which are
    then read with foreach_get. The temporary object, mesh and node tree are removed before
    returning; the depsgraph is re-evaluated, so call this before opening evaluated_mesh().
    """
    if not group_names:
        raise InputError("no vertex group names given")
    missing = [name for name in group_names if obj.vertex_groups.get(name) is None]
    if missing:
        raise InputError("'%s' has no vertex group named %s" % (obj.name, ", ".join(map(repr, missing))))
    depsgraph = context.evaluated_depsgraph_get()
    # new_from_object copies the undeformed mesh of an original object, the final one of an evaluated.
    source = obj.evaluated_get(depsgraph) if evaluated else obj
    mesh = bpy.data.meshes.new_from_object(source, preserve_all_data_layers=True, depsgraph=depsgraph)
    attribute_names = ["tessa_vertex_group_%d" % k for k in range(len(group_names))]
    tree = _vertex_group_reader(group_names, attribute_names)
    reader = bpy.data.objects.new(".tessa_vertex_group_reader", mesh)
    try:
        reader.modifiers.new("Tessa", "NODES").node_group = tree
        context.scene.collection.objects.link(reader)
        with evaluated_mesh(reader, context.evaluated_depsgraph_get()) as evaluated:
            columns = [read_attribute(evaluated, name) for name in attribute_names]
    finally:
        bpy.data.objects.remove(reader)
        bpy.data.meshes.remove(mesh)
        bpy.data.node_groups.remove(tree)
    return np.stack(columns, axis=1).astype(np.float64)


def write_vertex_group(context, obj, name, weights):
    """Sets obj's vertex group `name` (created, or replaced) to the per-vertex weights ((n,), in
    [0, 1]); vertices of weight 0 are left out of the group. Returns the vertex group.

    Goes through a float attribute and Blender's attribute-to-vertex-group conversion, which copies
    in bulk; obj must be a mesh object in Object Mode.
    """
    mesh = obj.data
    weights = np.asarray(weights, dtype=np.float32)
    if weights.shape != (len(mesh.vertices),):
        raise InputError("vertex group '%s' needs %d weights, got shape %s"
                         % (name, len(mesh.vertices), weights.shape))
    existing = obj.vertex_groups.get(name)
    if existing is not None:
        obj.vertex_groups.remove(existing)
    attribute = write_attribute(mesh, name, np.clip(weights, 0.0, 1.0), "POINT", "FLOAT")
    mesh.attributes.active = attribute
    with context.temp_override(object=obj, active_object=obj):
        bpy.ops.geometry.attribute_convert(mode="VERTEX_GROUP")
    return obj.vertex_groups[name]
