# Headless Blender check of a Marionette FBX export:
#   blender -b --factory-startup --python-exit-code 1 --python tests/tools/check_fbx.py -- FILE.fbx FRAMES [PELVIS.txt]
# Imports the file with Blender's own FBX importer and checks: one armature with the 24 SMPL bone
# names, an action spanning FRAMES frames, and (when PELVIS.txt is given: one "x y z" line per
# frame, metres, Y up) the pelvis path. The pelvis is compared through quantities that do not
# depend on Blender's axis conversion: height above the ground and horizontal distance from the origin.
import math
import sys

import bpy

SMPL = ["pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
        "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar",
        "right_collar", "head", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
        "left_wrist", "right_wrist", "left_hand", "right_hand"]


def fail(msg):
    raise RuntimeError("check_fbx: " + msg)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 2:
        fail("usage: -- FILE.fbx FRAMES [PELVIS.txt]")
    path, frames = argv[0], int(argv[1])
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.fbx(filepath=path)
    arms = [o for o in bpy.context.scene.objects if o.type == 'ARMATURE']
    if len(arms) != 1:
        fail("expected one armature, got %d" % len(arms))
    arm = arms[0]
    names = sorted(b.name for b in arm.data.bones)
    if names != sorted(SMPL):
        fail("bone names differ: %s" % names)
    meshes = [o for o in bpy.context.scene.objects if o.type == 'MESH']
    if len(meshes) != 1 or not meshes[0].vertex_groups:
        fail("expected one skinned mesh")
    act = arm.animation_data.action if arm.animation_data else None
    if act is None:
        fail("armature has no action")
    lo, hi = act.frame_range
    if round(hi - lo) + 1 != frames:
        fail("action spans %s..%s, expected %d frames" % (lo, hi, frames))
    if len(argv) >= 3:
        want = [tuple(map(float, ln.split())) for ln in open(argv[2]) if ln.strip()]
        scene = bpy.context.scene
        worst = 0.0
        for i, (x, y, z) in enumerate(want):
            scene.frame_set(int(lo) + i)
            p = arm.matrix_world @ arm.pose.bones["pelvis"].head
            worst = max(worst, abs(p.z - y), abs(math.hypot(p.x, p.y) - math.hypot(x, z)))
        if worst > 2e-3:
            fail("pelvis path differs by %.4f m" % worst)
    print("check_fbx: OK (%d bones, %d frames)" % (len(names), frames))


main()
