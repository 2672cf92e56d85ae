# Renders a baked .glb in Blender 3.4 with Cycles, as imported by Blender's own glTF importer:
# checks the glass material came in as glass (transmission ~1, IOR ~1.52) and which panes and
# shards are shown at each time, and renders a 640x360 picture at each time given.
# Usage:
#   blender -b --python render.py -- FILE.glb OUT_PREFIX t=name [t=name ...]
#   e.g. blender -b --python render.py -- out/window.glb ../glass-blender 0=whole 0.1=flying
# writes ../glass-blender-whole.png and ../glass-blender-flying.png.
import math
import sys

import numpy

numpy.bool = bool  # Blender 3.4's glTF importer still uses it (gone in NumPy 2)
import bpy
import mathutils

args = sys.argv[sys.argv.index("--") + 1:]
glb, prefix, shots = args[0], args[1], args[2:]
FPS = 60
# The view, in glTF coordinates (Y up, m): as the three.js page's.
EYE, AT = (-3.4, 1.7, -4.6), (0.0, 1.2, -1.3)


def blender(p):
    """A glTF point (Y up) in Blender's frame (Z up), as the importer converts them."""
    return mathutils.Vector((p[0], -p[2], p[1]))


bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = FPS
bpy.ops.import_scene.gltf(filepath=glb)

# The glass, as the importer made it: a Principled BSDF with transmission and IOR.
for name in ("glass", "glass-interior"):
    m = bpy.data.materials.get(name)
    bsdf = next(n for n in m.node_tree.nodes if n.type == "BSDF_PRINCIPLED")
    t, ior = bsdf.inputs["Transmission"].default_value, bsdf.inputs["IOR"].default_value
    print(f"material {name}: transmission {t:.3f}, IOR {ior:.3f}, blend {m.blend_method}")
    if name == "glass":
        assert abs(t - 1.0) < 1e-3 and abs(ior - 1.52) < 1e-3, (t, ior)

# t = 0 is the first key of the animation.
animated = [o for o in scene.objects if o.animation_data and o.animation_data.action]
first = min(fc.keyframe_points[0].co.x for o in animated for fc in o.animation_data.action.fcurves)

cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(cam)
cam.location = blender(EYE)
cam.rotation_euler = (blender(AT) - cam.location).to_track_quat("-Z", "Y").to_euler()
cam.data.angle_y = math.radians(38)
cam.data.sensor_fit = "VERTICAL"
scene.camera = cam
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
sun.data.energy = 3.0
sun.rotation_euler = (math.radians(50), 0.0, math.radians(-35))
scene.collection.objects.link(sun)
world = bpy.data.worlds.new("sky")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.55, 0.62, 0.72, 1.0)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
scene.world = world

scene.render.engine = "CYCLES"
scene.cycles.samples = 16
scene.cycles.use_denoising = False
scene.cycles.device = "CPU"
scene.render.resolution_x, scene.render.resolution_y = 640, 360
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "PNG"
scene.view_settings.view_transform = "Filmic"

for shot in shots:
    t, name = shot.split("=")
    frame = first + float(t) * FPS
    scene.frame_set(int(math.floor(frame)), subframe=frame - math.floor(frame))
    shown = lambda o: o.matrix_world.to_scale().x > 0.0
    whole = sum(1 for o in scene.objects if o.name == "pane" and shown(o))
    shards = sum(1 for o in scene.objects if o.name.startswith("pane-shard-") and shown(o))
    print(f"t = {t} s (frame {frame:.2f}): {whole} whole pane(s), {shards} shards shown")
    scene.render.filepath = f"{prefix}-{name}.png"
    bpy.ops.render.render(write_still=True)
    print(f"wrote {scene.render.filepath}")
