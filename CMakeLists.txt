cmake_minimum_required(VERSION 3.25)
project(marionette VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(MARIONETTE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MARIONETTE_TESTS "Build the tests" ON)
option(MARIONETTE_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)

add_compile_options(-Wall -Wextra)
if(MARIONETTE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# ---- core: math, skeleton, motion, body, io (no GL, GLFW or ImGui) ----
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
file(GLOB_RECURSE ASSET_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/*.json)
list(JOIN ASSET_FILES "|" ASSET_FILES_ARG)  # a ';' list would split into separate arguments
set(ASSETS_CPP ${CMAKE_BINARY_DIR}/generated/embedded_assets.cpp)
add_custom_command(
  OUTPUT ${ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ASSETS_CPP} "-DFILES=${ASSET_FILES_ARG}" -DBASE=${CMAKE_SOURCE_DIR}/assets
          -DNAMESPACE=mar -DFUNC=embeddedAsset -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${ASSET_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding assets" VERBATIM)
add_library(marionette_core STATIC ${CORE_SOURCES} ${ASSETS_CPP})
target_include_directories(marionette_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(marionette_core PUBLIC GLM_ENABLE_EXPERIMENTAL GLM_FORCE_CTOR_INIT)
# The motion database (assets/mocap/cmu.mdb) is read from the source tree when not installed.
# The mannequin disk cache is keyed by the mesher's source, so an edited mesher never reads an old body.
# Floats differ between compilers and flags (FMA contraction, sanitizers), so those are in the key too.
set(MESHER_SOURCES ${CMAKE_SOURCE_DIR}/core/body/mannequin.cpp ${CMAKE_SOURCE_DIR}/core/body/mannequin.h
    ${CMAKE_SOURCE_DIR}/core/body/body_mesh.cpp ${CMAKE_SOURCE_DIR}/core/body/body_mesh.h)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MESHER_SOURCES})
set(MESHER_HASH "${CMAKE_CXX_COMPILER_ID}${CMAKE_CXX_COMPILER_VERSION}${CMAKE_BUILD_TYPE}${CMAKE_CXX_FLAGS}${MARIONETTE_SANITIZE}${MARIONETTE_FUZZ}")
foreach(f ${MESHER_SOURCES})
  file(MD5 ${f} h)
  string(APPEND MESHER_HASH ${h})
endforeach()
string(MD5 MESHER_HASH "${MESHER_HASH}")
set_property(SOURCE core/body/mannequin_cache.cpp APPEND PROPERTY COMPILE_DEFINITIONS MARIONETTE_MESHER_HASH="${MESHER_HASH}")
set_property(SOURCE core/mocap/mocap_model.cpp APPEND PROPERTY COMPILE_DEFINITIONS MARIONETTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(marionette_core PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
# assimp (libassimp-dev) reads FBX characters (--character RIG.fbx); optional: without it the reader says so.
find_package(assimp QUIET)
if(assimp_FOUND)
  # Headers only: core/io/character_fbx.cpp opens the library when an FBX is first read, so the
  # commands that never read one do not load and relocate it at start-up.
  target_include_directories(marionette_core PRIVATE $<TARGET_PROPERTY:assimp::assimp,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(marionette_core PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(marionette_core PUBLIC MARIONETTE_HAVE_ASSIMP)
  set_property(SOURCE core/io/character_fbx.cpp APPEND PROPERTY COMPILE_DEFINITIONS MARIONETTE_ASSIMP_SONAME="$<TARGET_SONAME_FILE_NAME:assimp::assimp>")
  message(STATUS "assimp ${assimp_VERSION}: FBX characters enabled")
else()
  message(STATUS "assimp not found: FBX characters disabled (install libassimp-dev)")
endif()

# ---- shaders embedded into the binary at build time ----
file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.vert ${CMAKE_SOURCE_DIR}/shaders/*.frag)
list(JOIN SHADER_FILES "|" SHADER_FILES_ARG)
set(SHADER_CPP ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SHADER_CPP} "-DFILES=${SHADER_FILES_ARG}" -DBASE=${CMAKE_SOURCE_DIR}/shaders
          -DNAMESPACE=mar::render -DFUNC=embeddedShader -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${SHADER_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding shaders" VERBATIM)

# ---- render: GL 3.3 core renderer and its three contexts (no ImGui) ----
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp)
add_library(marionette_render STATIC ${RENDER_SOURCES} ${SHADER_CPP})
target_link_libraries(marionette_render PUBLIC marionette_core glfw PkgConfig::STB PNG::PNG ${CMAKE_DL_LIBS})
# The CPU rasteriser's per-pixel loops vectorise at -O3 (GCC's -O2 leaves loops of unknown length
# scalar). No fast-math: the same float operations, so the same pixels.
set_property(SOURCE render/soft_renderer.cpp render/antialias.cpp APPEND PROPERTY COMPILE_OPTIONS $<$<CONFIG:Release,RelWithDebInfo>:-O3>)

# ---- ui: the editor (Dear ImGui) ----
file(GLOB UI_SOURCES CONFIGURE_DEPENDS ui/*.cpp)
add_library(marionette_ui STATIC ${UI_SOURCES})
target_link_libraries(marionette_ui PUBLIC marionette_render PkgConfig::IMGUI Threads::Threads)

# ---- app ----
file(GLOB APP_SOURCES CONFIGURE_DEPENDS app/*.cpp bench/*.cpp)
add_executable(marionette ${APP_SOURCES})
target_link_libraries(marionette PRIVATE marionette_ui)
# Relative relocations packed (DT_RELR, glibc >= 2.36): the loader walked ~46k of them at every start.
include(CheckLinkerFlag)
check_linker_flag(CXX "-Wl,-z,pack-relative-relocs" MARIONETTE_HAVE_RELR)
if(MARIONETTE_HAVE_RELR)
  target_link_options(marionette PRIVATE "-Wl,-z,pack-relative-relocs")
endif()
set_property(SOURCE bench/bench.cpp APPEND PROPERTY COMPILE_DEFINITIONS MARIONETTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(MARIONETTE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MARIONETTE_FUZZ)
  add_subdirectory(fuzz)
endif()
