# libFuzzer harnesses, one per parser that a user's file or text reaches (issue 16). Configure with
# clang in a build dir of its own: scripts/fuzz.sh does
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DMARIONETTE_FUZZ=ON -DMARIONETTE_TESTS=OFF
# Core is instrumented for coverage (fuzzer-no-link) and checked by ASan + UBSan; UB aborts.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MARIONETTE_FUZZ needs clang (libFuzzer): CXX=clang++ cmake -DMARIONETTE_FUZZ=ON ...")
endif()

set(MAR_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(marionette_core PRIVATE -fsanitize=fuzzer-no-link ${MAR_FUZZ_SAN})

set(MAR_FUZZ_HARNESSES bvh asf_amc motion_json project_json stmc npz glb prompt edit fbx)
foreach(h ${MAR_FUZZ_HARNESSES})
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_compile_options(fuzz_${h} PRIVATE -fsanitize=fuzzer ${MAR_FUZZ_SAN})
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer ${MAR_FUZZ_SAN})
  target_link_libraries(fuzz_${h} PRIVATE marionette_core)
  target_include_directories(fuzz_${h} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endforeach()
add_custom_target(fuzz_all)
foreach(h ${MAR_FUZZ_HARNESSES})
  add_dependencies(fuzz_all fuzz_${h})
endforeach()

# Writes the binary seeds (tiny .glb/.fbx with a one-triangle body, AMASS .npz) from a motion
# JSON; not part of fuzz_all. fuzz/README.md says how the corpus was made.
add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_compile_options(fuzz_make_seeds PRIVATE ${MAR_FUZZ_SAN})
target_link_options(fuzz_make_seeds PRIVATE ${MAR_FUZZ_SAN})
target_link_libraries(fuzz_make_seeds PRIVATE marionette_core)
