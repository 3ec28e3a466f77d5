cmake_minimum_required(VERSION 3.20)
project(kneexo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(KX_WERROR "Treat warnings as errors" OFF)
option(KX_SANITIZE "Build with AddressSanitizer and UBSan (with float-cast-overflow)" OFF)
option(KX_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
option(KX_CI_SANITIZE "Register the whole suite under ASan+UBSan (scripts/sanitize.sh) as a ctest" OFF)
option(KX_CI_FUZZ "Register bounded fuzzing (scripts/fuzz.sh, KX_FUZZ_SECONDS per target) as a ctest" OFF)

add_compile_options(-Wall -Wextra)
# Programs depend only on the shared libraries they use (the memcheck test
# of a session must not load FFmpeg: its libhwy stops valgrind with SIGILL).
add_link_options(-Wl,--as-needed)
if(KX_WERROR)
  add_compile_options(-Werror)
endif()
if(KX_SANITIZE)
  # float-cast-overflow: a double out of an integer's range cast to it
  # (gcc's -fsanitize=undefined leaves it out).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# libkneexo (a shared library of physics + io + sessions) is made of the
# same objects as the static layers, so they are position independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
# Rendering (issue 5): OSMesa exports the GL entry points itself (compile with
# GL_GLEXT_PROTOTYPES, never also link libGL); FFmpeg for H.264/MP4; libpng
# for stills; FreeType for the HUD's text.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(AVCODEC REQUIRED IMPORTED_TARGET libavcodec)
pkg_check_modules(AVFORMAT REQUIRED IMPORTED_TARGET libavformat)
pkg_check_modules(AVUTIL REQUIRED IMPORTED_TARGET libavutil)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
# The live window (issue 7): plain Xlib, no GL context (OSMesa draws).
pkg_check_modules(X11 REQUIRED IMPORTED_TARGET x11)
find_package(Threads REQUIRED)

# The layers (README, "Layout"): each folder one static library, depending
# only on the layers below it:
#   physics <- io <- sessions <- {render, report, studies} <- app
# and one edge beside: report -> studies (the study page reads study.sqlite).
# physics: the model, mesh mass properties, kinematics, reference dynamics,
# gait law, the Bullet shim, kx_base.h.  No files, YAML or GL.
file(GLOB KX_PHYSICS_SRC CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/physics/*.c ${CMAKE_SOURCE_DIR}/physics/*.cpp)
add_library(kxphysics STATIC ${KX_PHYSICS_SRC})
target_include_directories(kxphysics PUBLIC ${CMAKE_SOURCE_DIR}/physics)
target_link_libraries(kxphysics PUBLIC PkgConfig::BULLET m)

# io: YAML reading, the model file, mesh import (assimp), gait CSV, PNG,
# SHA-256, atomic file replacement, checked numbers from text, the clock,
# the assets.
file(GLOB KX_IO_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/io/*.c)
add_library(kxio STATIC ${KX_IO_SRC})
target_include_directories(kxio PUBLIC ${CMAKE_SOURCE_DIR}/io)
# assimp is dlopen'd by the first mesh import (io/kx_mesh_load.c): only its
# headers at build time, so a start served by the mesh cache never maps it.
string(REGEX MATCH "^[0-9]+" KX_ASSIMP_MAJOR "${ASSIMP_VERSION}")
target_include_directories(kxio PRIVATE ${ASSIMP_INCLUDE_DIRS})
target_link_libraries(kxio PUBLIC kxphysics
  PRIVATE PkgConfig::YAML PkgConfig::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(kxio PUBLIC
  KX_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets"
  KX_VERSION="${PROJECT_VERSION}"
  PRIVATE KX_ASSIMP_SONAME="libassimp.so.${KX_ASSIMP_MAJOR}"
  KX_ASSIMP_VERSION="${ASSIMP_VERSION}")

# sessions: scripts, checks, motion law, runner, session, live control, the
# run directory written (kx_log, kx_runlog) and read (kx_runread).
file(GLOB KX_SESSIONS_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sessions/*.c)
add_library(kxsessions STATIC ${KX_SESSIONS_SRC})
target_include_directories(kxsessions PUBLIC ${CMAKE_SOURCE_DIR}/sessions)
target_link_libraries(kxsessions PUBLIC kxio PRIVATE PkgConfig::CJSON)

# render: renderer (OSMesa), HUD (FreeType), video (FFmpeg through dlopen,
# its own thread), replay of a run directory, the live window (Xlib).
# FFmpeg only for its headers: kx_video.c loads the libraries with dlopen
# (linking libavcodec pulls libhwy, whose start-up code stops valgrind).
# kxrender is the static library the tests and benchmarks link; the kneexo
# command never links it: it opens the module kneexo-render.so (below) with
# dlopen for the commands that draw, so the others never load Mesa, LLVM,
# FreeType or X11 (issue 11, item 5).
file(GLOB KX_RENDER_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/render/*.c)
list(REMOVE_ITEM KX_RENDER_SRC ${CMAKE_SOURCE_DIR}/render/kx_render_module.c)
add_library(kxrender STATIC ${KX_RENDER_SRC})
target_include_directories(kxrender PUBLIC ${CMAKE_SOURCE_DIR}/render)
target_link_libraries(kxrender PUBLIC kxsessions
  PRIVATE PkgConfig::OSMESA PkgConfig::FREETYPE PkgConfig::X11 Threads::Threads
          ${CMAKE_DL_LIBS})
target_include_directories(kxrender PRIVATE ${AVFORMAT_INCLUDE_DIRS}
  ${AVCODEC_INCLUDE_DIRS} ${AVUTIL_INCLUDE_DIRS})
# The render module: kxrender (and the parts of the layers below it that it
# uses, its own copies) behind one exported entry point
# (render/kx_render_module.h; render/module.map hides every other symbol).
# Built beside the kneexo binary, installed in <libdir>/kneexo/.
add_library(kxrender_module MODULE ${CMAKE_SOURCE_DIR}/render/kx_render_module.c)
set_target_properties(kxrender_module PROPERTIES OUTPUT_NAME kneexo-render PREFIX ""
  LINKER_LANGUAGE CXX LINK_DEPENDS ${CMAKE_SOURCE_DIR}/render/module.map)
target_link_libraries(kxrender_module PRIVATE kxrender)
target_link_options(kxrender_module PRIVATE
  -Wl,--version-script=${CMAKE_SOURCE_DIR}/render/module.map)
# Every symbol resolved at link time (clang does not link the sanitizer
# runtime into shared objects, so not there).
if(NOT KX_SANITIZE OR CMAKE_C_COMPILER_ID STREQUAL "GNU")
  target_link_options(kxrender_module PRIVATE -Wl,--no-undefined)
endif()

# report: compare and goldens, plots (gnuplot), the HTML report (issue 15):
# its page script and style sheet are compiled in as C strings by
# report/embed.cmake; its dense overlays are PNGs (libpng).
file(GLOB KX_REPORT_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/report/*.c)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/kx_report_assets.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/kx_report_assets.c
          -DJS=${CMAKE_SOURCE_DIR}/report/kx_report.js
          -DCSS=${CMAKE_SOURCE_DIR}/report/kx_report.css
          -P ${CMAKE_SOURCE_DIR}/report/embed.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/report/kx_report.js ${CMAKE_SOURCE_DIR}/report/kx_report.css
          ${CMAKE_SOURCE_DIR}/report/embed.cmake
  VERBATIM)
add_library(kxreport STATIC ${KX_REPORT_SRC} ${CMAKE_BINARY_DIR}/kx_report_assets.c)
target_include_directories(kxreport PUBLIC ${CMAKE_SOURCE_DIR}/report)
# The study page (kx_report_study) reads a study folder through studies/'s
# kx_studydb: the one edge between the layers of rank 3 (report -> studies;
# studies never sees report).
target_link_libraries(kxreport PUBLIC kxsessions kxstudies PRIVATE PkgConfig::CJSON PkgConfig::PNG)

# studies: --set overrides on a script's document, study files, the study
# database (issue 14).  On sessions only, beside render; report reads study
# databases, so report links it (the edge above), never the other way.
file(GLOB KX_STUDIES_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/studies/*.c)
add_library(kxstudies STATIC ${KX_STUDIES_SRC})
target_include_directories(kxstudies PUBLIC ${CMAKE_SOURCE_DIR}/studies)
target_link_libraries(kxstudies PUBLIC kxsessions
  PRIVATE PkgConfig::YAML PkgConfig::CJSON PkgConfig::SQLITE m)
target_compile_definitions(kxstudies PRIVATE _POSIX_C_SOURCE=200809L)

# app: the command table, argument handling, one file per command, the live
# window (Xlib) -- everything but main() as a library for tests and bench.
file(GLOB KX_APP_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.c)
list(REMOVE_ITEM KX_APP_SRC ${CMAKE_SOURCE_DIR}/app/main.c)
add_library(kxapp STATIC ${KX_APP_SRC})
target_include_directories(kxapp PUBLIC ${CMAKE_SOURCE_DIR}/app)
# app sees render/'s headers for the module's interface and the options'
# types only; it does not link kxrender (kx_render_load opens the module).
target_include_directories(kxapp PRIVATE ${CMAKE_SOURCE_DIR}/render)
target_link_libraries(kxapp PUBLIC kxreport kxstudies kxsessions PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
# Where the installed kneexo finds the module: from bin/ to <libdir>/kneexo.
string(REGEX REPLACE "[^/]+" ".." KX_BIN_UP "${CMAKE_INSTALL_BINDIR}")
target_compile_definitions(kxapp PRIVATE
  KX_RENDER_MODULE_REL="${KX_BIN_UP}/${CMAKE_INSTALL_LIBDIR}/kneexo")

# libkneexo: physics + io + sessions as one shared library for other
# programs (installed with its public headers and kneexo.pc; Bullet,
# assimp, libyaml, libpng and cJSON are private to it: no header of it
# includes theirs).
add_library(libkneexo SHARED $<TARGET_OBJECTS:kxphysics> $<TARGET_OBJECTS:kxio>
  $<TARGET_OBJECTS:kxsessions>)
set_target_properties(libkneexo PROPERTIES OUTPUT_NAME kneexo LINKER_LANGUAGE CXX
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(libkneexo PRIVATE PkgConfig::BULLET PkgConfig::YAML
  PkgConfig::PNG PkgConfig::CJSON m ${CMAKE_DL_LIBS})

# The layer a program needs: every kx_*.h it includes names its folder's
# library (a test links only the layers it uses; kx_test.h is the tests').
function(kx_layers_of src out)
  file(STRINGS ${src} incs REGEX "^#include \"kx_[A-Za-z0-9_]+\\.h\"")
  set(libs)
  foreach(line ${incs})
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" h "${line}")
    foreach(layer physics io sessions render report studies app)
      if(EXISTS ${CMAKE_SOURCE_DIR}/${layer}/${h})
        list(APPEND libs kx${layer})
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES libs)
  if(NOT libs)
    set(libs kxapp)
  endif()
  set(${out} ${libs} PARENT_SCOPE)
endfunction()

# libFuzzer targets (scripts/fuzz.sh configures a clang build with this on).
if(KX_FUZZ)
  add_subdirectory(fuzz)
endif()

add_executable(kneexo app/main.c)
target_link_libraries(kneexo PRIVATE kxapp)
add_dependencies(kneexo kxrender_module)   # a build of kneexo can draw
set_target_properties(kneexo PROPERTIES LINKER_LANGUAGE CXX)

# Installation: the command, its render module, the data folder (found at run time by
# io/kx_assets.c: $KNEEXO_DATA, then ../share/kneexo beside the executable
# or the library, then the source tree), the library, headers, kneexo.pc.
install(TARGETS kneexo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS kxrender_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/kneexo)
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kneexo
        PATTERN meshgen EXCLUDE)
install(TARGETS libkneexo LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB KX_PUBLIC_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/physics/*.h
     ${CMAKE_SOURCE_DIR}/io/*.h ${CMAKE_SOURCE_DIR}/sessions/*.h)
install(FILES ${KX_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kneexo)
# kneexo.pc is relocatable: its prefix is found from where it lies
# (${pcfiledir}), so `cmake --install --prefix DIR` works anywhere.
string(REGEX REPLACE "[^/]+" ".." KX_PC_UP "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
configure_file(${CMAKE_SOURCE_DIR}/scripts/kneexo.pc.in ${CMAKE_BINARY_DIR}/kneexo.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/kneexo.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)


# Mesh generator (regenerates assets/meshes/*.obj).
if(EXISTS ${CMAKE_SOURCE_DIR}/assets/meshgen/kx_meshgen.c)
  add_executable(kx_meshgen assets/meshgen/kx_meshgen.c physics/kx_meshgen.c physics/kx_mesh.c)
  target_include_directories(kx_meshgen PRIVATE ${CMAKE_SOURCE_DIR}/physics)
  target_link_libraries(kx_meshgen PRIVATE m)
endif()

# Benchmarks (not tests).
file(GLOB KX_BENCH_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.c)
foreach(src ${KX_BENCH_SRC})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  kx_layers_of(${src} layers)     # bench_render: kxrender itself
  target_link_libraries(${name} PRIVATE kxapp ${layers})
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
endforeach()

enable_testing()
# Unit tests: every tests/test_*.c is one executable and one ctest.
file(GLOB KX_TEST_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${KX_TEST_SRC})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  kx_layers_of(${src} layers)
  target_link_libraries(${name} PRIVATE ${layers})
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()
# End-to-end tests of the command: tests/cli/*.sh, run with the binary's path.
file(GLOB KX_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli/*.sh)
list(REMOVE_ITEM KX_CLI_TESTS ${CMAKE_SOURCE_DIR}/tests/cli/lib.sh)   # sourced, not a test
foreach(sh ${KX_CLI_TESTS})
  get_filename_component(name ${sh} NAME_WE)
  add_test(NAME cli_${name} COMMAND sh ${sh} $<TARGET_FILE:kneexo>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

# The Slurm test exits 77 (skipped) when not root or without Slurm.
if(TEST cli_slurm)
  set_tests_properties(cli_slurm PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The CI stages as tests (scripts/test.sh turns them on): each uses both
# cores, so ctest runs it alone.  sanitize.sh builds build-asan without these
# options, so the suite it runs does not contain itself.
if(KX_CI_SANITIZE)
  add_test(NAME sanitizer_suite COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/sanitize.sh
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sanitizer_suite PROPERTIES PROCESSORS 2 TIMEOUT 3600)
endif()
if(KX_CI_FUZZ)
  add_test(NAME fuzz_bounded COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(fuzz_bounded PROPERTIES PROCESSORS 2 TIMEOUT 1800)
endif()
