# Headless Blender check of a Marionette export (.glb, .bvh or .fbx):
#   blender -b --factory-startup --python blender_roundtrip.py -- FILE REFERENCE.json
# REFERENCE is the same motion as Marionette motion JSON (world joint positions per frame).
# Checks: 24 bones with the SMPL names, the frame count at the stated fps, the pelvis path within
# 1 cm of ours, feet on the ground, and the body facing the expected way. Exits 1 on failure.
import builtins, json, math, sys

import bpy

# Debian's Blender 3.4 needs two patches with Python 3.11 / numpy 1.24:
_open = builtins.open
def _open_no_u(file, mode="r", *a, **k):  # its BVH importer opens files with mode 'rU'
    return _open(file, mode.replace("U", ""), *a, **k)
try:
    import numpy
    if not hasattr(numpy, "bool"):  # its glTF importer uses numpy.bool
        numpy.bool = bool
except ImportError:
    pass

argv = sys.argv[sys.argv.index("--") + 1:]
path, ref_path = argv[0], argv[1]
ref = json.load(open(ref_path))
fps = int(round(ref["fps"]))
frames = ref["frames"]
names = ref["joint_names"]
positions = ref["positions"]

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = fps  # keys land at time x scene fps
ext = path.lower().rsplit(".", 1)[-1]
if ext in ("glb", "gltf"):
    bpy.ops.import_scene.gltf(filepath=path)
elif ext == "bvh":
    import io_anim_bvh.import_bvh as ib
    ib.open = _open_no_u
    bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, axis_forward="-Z", axis_up="Y", update_scene_fps=True,
                            update_scene_duration=True)
elif ext == "fbx":
    bpy.ops.import_scene.fbx(filepath=path)
else:
    print("unsupported file", path); sys.exit(2)

arms = [o for o in scene.objects if o.type == "ARMATURE"]
errors = []
if len(arms) != 1:
    errors.append("expected one armature, found %d" % len(arms))
    print("\n".join(errors)); sys.exit(1)
arm = arms[0]
bones = [b.name for b in arm.data.bones]
missing = [n for n in names if n not in bones]
if len(bones) != 24 or missing:
    errors.append("bones: %d, missing %s" % (len(bones), missing[:5]))

action = arm.animation_data.action if arm.animation_data else None
if action is None:
    errors.append("no animation")
else:
    lo, hi = action.frame_range
    count = int(round(hi - lo)) + 1
    if abs(count - frames) > 1:
        errors.append("frame count %d, expected %d" % (count, frames))

# Blender is Z up; our files are Y up: (x, y, z)_ours -> (x, -z, y)_blender.
def ours_to_blender(p):
    return (p[0], -p[2], p[1])

worst = 0.0
low = 1e9
start = int(action.frame_range[0]) if action else 1
for f in range(0, frames, max(1, frames // 30)):
    scene.frame_set(start + f)
    pose_bone = arm.pose.bones["pelvis"]
    world = arm.matrix_world @ pose_bone.head
    want = ours_to_blender(positions[f][0])
    worst = max(worst, math.dist(tuple(world), want))
    for foot in ("left_foot", "right_foot", "left_ankle", "right_ankle"):
        if foot in arm.pose.bones:
            low = min(low, (arm.matrix_world @ arm.pose.bones[foot].head).z)
if worst > 0.01:
    errors.append("pelvis path off by %.3f m" % worst)
if not (-0.03 < low < 0.15):
    errors.append("feet not on the ground: lowest foot joint at %.3f m" % low)

# Facing: the body's left (left_hip - right_hip) at frame 0 must match ours.
scene.frame_set(start)
lh = arm.matrix_world @ arm.pose.bones["left_hip"].head
rh = arm.matrix_world @ arm.pose.bones["right_hip"].head
want_l = ours_to_blender(positions[0][names.index("left_hip")])
want_r = ours_to_blender(positions[0][names.index("right_hip")])
dot = (lh - rh).normalized().dot(bpy.types.Object.bl_rna and __import__("mathutils").Vector(
    (want_l[0] - want_r[0], want_l[1] - want_r[1], want_l[2] - want_r[2])).normalized())
if dot < 0.95:
    errors.append("facing differs (hip axis dot %.2f)" % dot)

print("bones %d, frames %s, pelvis max error %.4f m, lowest foot %.3f m, facing dot %.3f" %
      (len(bones), frames, worst, low, dot))
if errors:
    print("FAIL: " + "; ".join(errors))
    sys.exit(1)
print("OK")
