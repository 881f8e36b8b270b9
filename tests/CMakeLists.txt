# One doctest binary; one CTest entry per test file (doctest --source-file filter) so a failure
# names its module.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(marionette_tests main.cpp support.cpp synth_checks.cpp ${TEST_SOURCES})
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
