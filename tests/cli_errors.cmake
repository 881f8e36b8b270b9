# Runs the marionette binary with bad files, options and numbers: each must exit non-zero with
# a one-line "marionette: ..." reason on stderr, and never crash (signals give no exit code).
# Usage: cmake -DEXE=path/to/marionette -DWORK=dir -P cli_errors.cmake
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/bad.json "{ \"fps\": 30, \"frames\": [ ")
file(WRITE ${WORK}/truncated.bvh "HIERARCHY\nROOT pelvis\n{\n OFFSET 0 0.9 0\n CHANNELS 6 Xposition")
file(WRITE ${WORK}/empty.json "")
file(WRITE ${WORK}/notes.txt "hello")
set(cases
  "render|${WORK}/bad.json|-o|${WORK}/x.png"
  "render|${WORK}/truncated.bvh|-o|${WORK}/x.png"
  "render|${WORK}/empty.json|-o|${WORK}/x.png"
  "render|${WORK}/missing.json|-o|${WORK}/x.png"
  "render|${WORK}/notes.txt|-o|${WORK}/x.png"
  "render|${WORK}|-o|${WORK}/x.png"
  "render|${WORK}/bad.json"
  "render|${WORK}/bad.json|-o|${WORK}/x.jpg"
  "render|a.json|b.json|-o|x.png"
  "render|--size|0x100|a.json|-o|x.png"
  "render|--size|banana|a.json|-o|x.png"
  "render|--backend|vulkan|a.json|-o|x.png"
  "render|--frame|1e99|a.json|-o|x.png"
  "render|--bogus"
  "generate"
  "generate|--action|walk"
  "generate|--action|moonwalk|-o|${WORK}/x.json"
  "generate|--action|walk|--count|-3|-o|${WORK}/x.json"
  "generate|--action|walk|--duration|nan|-o|${WORK}/x.json"
  "generate|--action|walk|--seed|abc|-o|${WORK}/x.json"
  "generate|--action|walk|-o|${WORK}/x.mp3"
  "generate|walk|--model|no-such-model|-o|${WORK}/x.json"
  "edit|${WORK}/bad.json|--text|faster|--model|no-such-model|-o|${WORK}/x.json"
  "render|${WORK}/bad.json|--model|no-such-model|-o|${WORK}/x.png"
  "export|${WORK}/bad.json|--model|no-such-model|-o|${WORK}/o.json"
  "export|${WORK}/bad.json|--character|${WORK}/rig.fbx|-o|${WORK}/o.glb"
  "export|${WORK}/bad.json|--character|${WORK}/truncated.bvh|-o|${WORK}/o.glb"
  "export|${WORK}/bad.json|--character|${WORK}/truncated.bvh|-o|${WORK}/o.bvh"
  "export|${WORK}/bad.json|--character|${WORK}/notes.txt|-o|${WORK}/o.bvh"
  "parse|walk|--model|no-such-model"
  "--library|${WORK}/missing.mdb|generate|walk|-o|${WORK}/x.json"
  "--library|${WORK}/bad.json|generate|walk|-o|${WORK}/x.json"
  "bench|extra"
  "metrics"
  "metrics|${WORK}/bad.json"
  "metrics|${WORK}/missing.bvh|--json"
  "metrics|--boundaries|x,y|${WORK}/bad.json"
  "parse"
  "export"
  "export|${WORK}/bad.json"
  "export|${WORK}/bad.json|-o|${WORK}/o.json"
  "export|${WORK}/bad.json|${WORK}/empty.json|-o|${WORK}/o.json"
  "export|${WORK}/bad.json|-o|${WORK}/dir|--shard|0/3"
  "export|${WORK}/bad.json|-o|${WORK}/dir|--shard|x"
  "import"
  "import|${WORK}/missing.npz|-o|${WORK}/o.json"
  "render|${WORK}/bad.json|-o|${WORK}/x.avi"
  "validate"
  "validate|${WORK}/bad.json"
  "generate|--timeline|${WORK}/notes.txt|-o|${WORK}/x.json"
  "generate|--timeline|${WORK}/bad.json|-o|${WORK}/x.json"
  "generate|--timeline|${WORK}/x.bvh|-o|${WORK}/x.json"
  "frobnicate"
  "--no-such-option"
)
set(failures "")
foreach(c ${cases})
  string(REPLACE "|" ";" args "${c}")
  execute_process(COMMAND ${EXE} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  string(STRIP "${err}" err)
  string(FIND "${err}" "\n" nl)
  if(NOT rc MATCHES "^[0-9]+$")
    list(APPEND failures "[${c}] crashed or timed out: ${rc}")
  elseif(rc EQUAL 0)
    list(APPEND failures "[${c}] exited 0")
  elseif(NOT err MATCHES "^marionette: ")
    list(APPEND failures "[${c}] no 'marionette:' reason: '${err}'")
  elseif(NOT nl EQUAL -1)
    list(APPEND failures "[${c}] reason is not one line: '${err}'")
  endif()
endforeach()
list(LENGTH cases n)
if(failures)
  string(REPLACE ";" "\n" msg "${failures}")
  message(FATAL_ERROR "CLI error handling failed:\n${msg}")
endif()
message(STATUS "all ${n} bad invocations exit non-zero with a one-line reason")
