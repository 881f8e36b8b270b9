# Headless Blender check of the skinned mesh in a Marionette export (.fbx or .glb):
#   blender -b --factory-startup --python-exit-code 1 --python tests/tools/check_skin.py -- FILE EXPECTED.txt FPS
# EXPECTED.txt holds our skinned vertices for a few frames: a line "frame F" (our frame index, 0-based)
# followed by one "x y z" line per vertex (metres, Y up). For each such frame, Blender's evaluated mesh
# (armature modifier applied) must match ours: every Blender vertex within 1 cm of one of ours and
# every one of ours within 1 cm of a Blender vertex (importers may split or merge vertices, so
# the comparison does not rely on vertex order), and the bounding-box height within 2 cm.
import math
import sys

import bpy
from mathutils import Vector
from mathutils.kdtree import KDTree

try:  # Debian's Blender 3.4 glTF importer uses numpy.bool, gone in numpy 1.24
    import numpy
    if not hasattr(numpy, "bool"):
        numpy.bool = bool
except ImportError:
    pass


def fail(msg):
    raise RuntimeError("check_skin: " + msg)


def read_expected(path):
    frames, cur = {}, None
    for ln in open(path):
        p = ln.split()
        if not p:
            continue
        if p[0] == "frame":
            cur = frames.setdefault(int(p[1]), [])
        else:
            x, y, z = map(float, p)
            cur.append(Vector((x, -z, y)))  # ours (Y up) -> Blender (Z up)
    return frames


def tree_of(points):
    t = KDTree(len(points))
    for i, p in enumerate(points):
        t.insert(p, i)
    t.balance()
    return t


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    path, expected, fps = argv[0], read_expected(argv[1]), int(argv[2])
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = fps  # glTF keys land at time x scene fps; the FBX importer sets the file's rate
    if path.lower().endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path)
    else:
        bpy.ops.import_scene.gltf(filepath=path)
    arms = [o for o in scene.objects if o.type == 'ARMATURE']
    meshes = [o for o in scene.objects if o.type == 'MESH']
    if len(arms) != 1 or len(meshes) != 1:
        fail("expected one armature and one mesh, got %d and %d" % (len(arms), len(meshes)))
    act = arms[0].animation_data.action if arms[0].animation_data else None
    start = int(round(act.frame_range[0])) if act else 1
    scale = scene.render.fps / float(fps)
    worst, worst_h = 0.0, 0.0
    for f, ours in sorted(expected.items()):
        scene.frame_set(start + int(round(f * scale)))
        dg = bpy.context.evaluated_depsgraph_get()
        ev = meshes[0].evaluated_get(dg)
        me = ev.to_mesh()
        got = [ev.matrix_world @ v.co for v in me.vertices]
        ev.to_mesh_clear()
        t_ours, t_got = tree_of(ours), tree_of(got)
        d1 = max(t_ours.find(p)[2] for p in got)
        d2 = max(t_got.find(p)[2] for p in ours)
        h_got = max(p.z for p in got) - min(p.z for p in got)
        h_ours = max(p.z for p in ours) - min(p.z for p in ours)
        print("check_skin: frame %d: %d vertices (ours %d), max distance %.4f / %.4f m, height %.4f m (ours %.4f), lowest %.4f m"
              % (f, len(got), len(ours), d1, d2, h_got, h_ours, min(p.z for p in got)))
        worst = max(worst, d1, d2)
        worst_h = max(worst_h, abs(h_got - h_ours))
    if worst > 0.01:
        fail("skinned vertices off by %.4f m" % worst)
    if worst_h > 0.02:
        fail("mesh height off by %.4f m" % worst_h)
    print("check_skin: OK (worst vertex %.5f m, height %.5f m)" % (worst, worst_h))


main()
