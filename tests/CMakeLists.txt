# One doctest binary; one CTest entry per test file (doctest --source-file filter) so a failure
# names its module.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(marionette_tests main.cpp support.cpp editor_support.cpp synth_checks.cpp ${TEST_SOURCES})
target_link_libraries(marionette_tests PRIVATE marionette_ui)
target_include_directories(marionette_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(marionette_tests PRIVATE
  MARIONETTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MARIONETTE_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output")
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND marionette_tests --source-file=*${name}.cpp --no-intro=true)
  set_tests_properties(${name} PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endforeach()

# Layering of core/ (core/README.md): no include points up, models only through core/model(s).
add_test(NAME layers COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_layers.sh ${CMAKE_SOURCE_DIR})

# The command line: bad files, options and numbers give a one-line reason and a non-zero exit.
add_test(NAME cli_errors COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:marionette>
         -DWORK=${CMAKE_BINARY_DIR}/test-output/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors.cmake)
set_tests_properties(cli_errors PROPERTIES TIMEOUT 600)
add_test(NAME cli_smoke COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:marionette>
         -DWORK=${CMAKE_BINARY_DIR}/test-output/smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.cmake)
set_tests_properties(cli_smoke PROPERTIES TIMEOUT 900)
add_test(NAME blender_roundtrip COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/skip_unless.sh blender
         ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:marionette> -DWORK=${CMAKE_BINARY_DIR}/test-output/blender
         -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/tools/blender_roundtrip.py -P ${CMAKE_CURRENT_SOURCE_DIR}/blender_roundtrip.cmake)
set_tests_properties(blender_roundtrip PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
