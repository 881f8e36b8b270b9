# Headless Blender: import a .glb and export it as .fbx (Blender's own FBX writer), for the FBX
# character reader's test:  blender -b --factory-startup --python glb_to_fbx.py -- IN.glb OUT.fbx
import sys

import bpy

try:  # Debian's Blender 3.4 glTF importer uses numpy.bool, gone in numpy 1.24
    import numpy
    if not hasattr(numpy, "bool"):
        numpy.bool = bool
except ImportError:
    pass

args = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=args[0])
bpy.ops.export_scene.fbx(filepath=args[1], add_leaf_bones=False, bake_anim=False)
