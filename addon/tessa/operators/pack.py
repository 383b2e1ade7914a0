"""tessa.pack_on_surface and tessa.pack_in_volume: pack the objects of a collection on the active
mesh's surface (a tile mosaic) or inside it (a container), as linked duplicates in a new collection.

Both read the active object's evaluated mesh and each object's evaluated mesh in its own object
space: a tile's footprint is its outline in its local XY plane, and an object is packed as its
convex hull. _tessa returns one object-to-base matrix per instance; the duplicates get
``base.matrix_world @ matrix``, so they follow the base's transform. Nothing is created before the
packing has succeeded, so an error or Esc leaves the scene as it was; while it runs in the window,
the current layout is drawn over the viewports (preview.py).
"""

import dataclasses

import bpy
import mathutils
import numpy as np

from .. import jobs, meshio, native, preview


@dataclasses.dataclass
class PackInputs:
    base_name: str
    base: tuple            # (V, F) of the base or container, in its object space
    source_names: list     # the collection's mesh objects, in order
    sources: list          # their (V, F)
    options: dict          # keyword arguments for _tessa
    collection_name: str
    preview: preview.InstancePreview  # the layouts as the packing goes, drawn while it runs


def _collection_meshes(context, collection_name, base):
    collection = bpy.data.collections.get(collection_name) if collection_name else None
    if collection is None:
        raise native.InputError("choose the collection of objects to pack (Collection)")
    objects = sorted((obj for obj in collection.all_objects if obj.type == "MESH" and obj != base),
                     key=lambda obj: obj.name)
    if not objects:
        raise native.InputError("the collection '%s' has no mesh objects besides the base" % collection.name)
    depsgraph = context.evaluated_depsgraph_get()
    meshes = [meshio.read_triangles(obj, depsgraph) for obj in objects]
    return [obj.name for obj in objects], [(m.V, m.F) for m in meshes]


class _PackOperator(jobs.JobOperator):
    """What both packing operators share: inputs, options and the duplicates they create."""

    bl_options = {"REGISTER", "UNDO"}

    collection: bpy.props.StringProperty(
        name="Collection", description="The objects to pack (its mesh objects, the active object excepted)")
    count: bpy.props.IntProperty(
        name="Count", min=0, default=0,
        description="Exactly this many copies, drawn evenly from the objects, at the largest common scale "
                    "(0: as many as fit at full size)")
    gap: bpy.props.FloatProperty(name="Gap", min=0.0, default=0.0, subtype="DISTANCE",
                                 description="Space kept between the packed objects")
    seed: bpy.props.IntProperty(name="Seed", min=0, default=1, description="Random seed of the initial layout")

    select_message = "Select the mesh to pack onto or into"

    def draw(self, context):
        layout = self.layout
        layout.prop_search(self, "collection", bpy.data, "collections")
        for name in self.option_names:
            layout.prop(self, name)

    def gather(self, context):
        base = context.active_object
        mesh = meshio.read_triangles(base, context.evaluated_depsgraph_get())
        names, sources = _collection_meshes(context, self.collection, base)
        return PackInputs(base.name, (mesh.V, mesh.F), names, sources, self.native_options(),
                          self.collection, preview.InstancePreview(sources, base.matrix_world))

    def apply(self, context, inputs, result):
        base = bpy.data.objects.get(inputs.base_name)
        sources = [bpy.data.objects.get(name) for name in inputs.source_names]
        if base is None or any(obj is None for obj in sources):
            raise native.InputError("an object was removed while packing")
        collection = bpy.data.collections.new("%s %s" % (inputs.collection_name, self.result_label))
        context.scene.collection.children.link(collection)
        world = base.matrix_world
        for source, matrix in zip(result["sources"], result["matrices"]):
            duplicate = sources[source].copy()  # a linked duplicate: same mesh data
            duplicate.matrix_world = world @ mathutils.Matrix(matrix.tolist())
            collection.objects.link(duplicate)
        measure = result.get("coverage", result.get("density"))
        self.report({"INFO"}, "%d copies in '%s', %s %.1f%%" % (len(result["sources"]), collection.name,
                                                                self.measure_label, 100 * measure))


class TESSA_OT_pack_on_surface(_PackOperator, bpy.types.Operator):
    """Cover the active mesh's surface with the objects of a collection as tiles (their outlines in \
their local XY planes), without overlap"""

    bl_idname = "tessa.pack_on_surface"
    bl_label = "Pack on Surface"
    job_label = "Tessa tile mosaic"
    result_label = "mosaic"
    measure_label = "coverage"
    option_names = ("count", "gap", "min_scale", "max_scale", "iterations", "seed", "align")

    min_scale: bpy.props.FloatProperty(name="Min Scale", min=0.01, default=0.8,
                                       description="Smallest scale factor of a tile")
    max_scale: bpy.props.FloatProperty(name="Max Scale", min=0.01, default=1.2,
                                       description="Largest scale factor of a tile")
    iterations: bpy.props.IntProperty(name="Iterations", min=1, default=40,
                                      description="Partition-and-fit iterations")

    align: bpy.props.EnumProperty(
        name="Align", default="NONE",
        items=[("NONE", "None", "Tiles turn freely to fit"),
               ("CURVATURE", "Curvature", "Tiles' X axes along the direction of least curvature, where the surface "
                                          "bends more one way than the other"),
               ("ATTRIBUTE", "Attribute", "Tiles' X axes along a vector attribute of the base's vertices")],
        description="What turns the tiles")
    direction_attribute: bpy.props.StringProperty(
        name="Direction", description="A vector attribute on the base's vertices (Align: Attribute)")

    def draw(self, context):
        super().draw(context)
        if self.align == "ATTRIBUTE" and context.active_object is not None:
            self.layout.prop_search(self, "direction_attribute", context.active_object.data, "attributes")

    def native_options(self):
        return {"count": self.count, "gap": self.gap, "scale_range": (self.min_scale, self.max_scale),
                "iterations": self.iterations, "seed": self.seed, "align_to_curvature": self.align == "CURVATURE"}

    def gather(self, context):
        inputs = super().gather(context)
        if self.align == "ATTRIBUTE":
            inputs.options["directions"] = self.directions(context.active_object, context.evaluated_depsgraph_get())
        return inputs

    def directions(self, base, depsgraph):
        with meshio.evaluated_mesh(base, depsgraph) as mesh:
            attribute = mesh.attributes.get(self.direction_attribute)
            if attribute is None or attribute.domain != "POINT" or attribute.data_type != "FLOAT_VECTOR":
                raise native.InputError("'%s' has no vector attribute on its vertices named '%s' (Direction)"
                                        % (base.name, self.direction_attribute))
            return meshio.read_attribute(mesh, self.direction_attribute).astype(np.float64)

    @staticmethod
    def compute(inputs, progress):
        return native.module().pack_on_surface(*inputs.base, inputs.sources, preview=inputs.preview.show,
                                               progress=progress, **inputs.options)


class TESSA_OT_pack_in_volume(_PackOperator, bpy.types.Operator):
    """Pack the objects of a collection densely inside the active mesh (closed), without overlap"""

    bl_idname = "tessa.pack_in_volume"
    bl_label = "Pack in Volume"
    job_label = "Tessa packing"
    result_label = "packing"
    measure_label = "density"
    option_names = ("count", "gap", "rotate", "iterations", "seed")

    rotate: bpy.props.BoolProperty(name="Rotate", default=True, description="Turn the objects freely in 3D")
    iterations: bpy.props.IntProperty(name="Iterations", min=1, default=150,
                                      description="Partition-and-fit iterations")

    def native_options(self):
        return {"count": self.count, "gap": self.gap, "rotate": self.rotate, "iterations": self.iterations,
                "seed": self.seed}

    @staticmethod
    def compute(inputs, progress):
        return native.module().pack_in_container(*inputs.base, inputs.sources, preview=inputs.preview.show,
                                                 progress=progress, **inputs.options)
