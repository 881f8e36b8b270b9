# Blender 3.4 (Debian) imports our .glb, .bvh and .fbx: 24 SMPL bones, the frame count, the pelvis
# path within 1 cm, feet on the ground, the right facing.
# Usage: cmake -DEXE=marionette -DWORK=dir -DSCRIPT=tests/tools/blender_roundtrip.py -P blender_roundtrip.cmake
# (tests/skip_unless.sh runs this only when blender is installed.)
find_program(BLENDER blender REQUIRED)
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${EXE} generate "walk forward then turn left and wave" -o ${WORK}/ref.json --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "generate failed")
endif()
foreach(ext glb bvh fbx)
  execute_process(COMMAND ${EXE} export ${WORK}/ref.json -o ${WORK}/ref.${ext} --quiet RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "export to ${ext} failed")
  endif()
  execute_process(COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1 --python ${SCRIPT} -- ${WORK}/ref.${ext} ${WORK}/ref.json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
  string(REGEX MATCH "bones [^\n]*" summary "${out}")
  message(STATUS "${ext}: ${summary}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "Blender check of .${ext} failed:\n${out}\n${err}")
  endif()
endforeach()
