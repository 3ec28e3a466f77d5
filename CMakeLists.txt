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

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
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

# physics: the model, kinematics, reference dynamics, gait law, Bullet shim.
file(GLOB KX_PHYSICS_SRC CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/physics/*.c ${CMAKE_SOURCE_DIR}/physics/*.cpp)
add_library(kxphysics STATIC ${KX_PHYSICS_SRC})
target_include_directories(kxphysics PUBLIC ${CMAKE_SOURCE_DIR}/physics)
target_link_libraries(kxphysics PUBLIC PkgConfig::BULLET m)

# sessions: YAML reading, scripts, motion law, runner, logs.
# (io/kx_path: checked path building, non-blocking open of regular files;
# built into kxsessions until io/ is its own library.)
file(GLOB KX_SESSIONS_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sessions/*.c
     ${CMAKE_SOURCE_DIR}/io/kx_path.c)
add_library(kxsessions STATIC ${KX_SESSIONS_SRC})
target_include_directories(kxsessions PUBLIC ${CMAKE_SOURCE_DIR}/sessions
                           ${CMAKE_SOURCE_DIR}/io)
target_link_libraries(kxsessions PUBLIC kxphysics PkgConfig::YAML)
target_compile_definitions(kxsessions PRIVATE _POSIX_C_SOURCE=200809L)

# app: everything but main() as a library, so tests and bench can use it.
file(GLOB KX_APP_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.c)
list(REMOVE_ITEM KX_APP_SRC ${CMAKE_SOURCE_DIR}/app/main.c)
add_library(kxapp STATIC ${KX_APP_SRC})
target_include_directories(kxapp PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(kxapp PUBLIC kxsessions kxphysics PkgConfig::ASSIMP PkgConfig::CJSON)
target_compile_definitions(kxapp PUBLIC
  KX_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets"
  KX_VERSION="${PROJECT_VERSION}")
# kxapp's renderer, video encoder (its own thread), PNG and HUD (issue 5).
# FFmpeg only for its headers: app/kx_video.c loads the libraries with dlopen
# (linking libavcodec pulls libhwy, whose start-up code stops valgrind).
target_link_libraries(kxapp PUBLIC PkgConfig::OSMESA PkgConfig::PNG
  PkgConfig::FREETYPE Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(kxapp PRIVATE ${AVFORMAT_INCLUDE_DIRS}
  ${AVCODEC_INCLUDE_DIRS} ${AVUTIL_INCLUDE_DIRS})
target_link_libraries(kxapp PUBLIC PkgConfig::X11)

# libFuzzer targets (scripts/fuzz.sh configures a clang build with this on).
if(KX_FUZZ)
  add_subdirectory(fuzz)
endif()

add_executable(kneexo app/main.c)
target_link_libraries(kneexo PRIVATE kxapp)
set_target_properties(kneexo PROPERTIES LINKER_LANGUAGE CXX)

# Mesh generator (regenerates assets/meshes/*.obj).
if(EXISTS ${CMAKE_SOURCE_DIR}/assets/meshgen/kx_meshgen.c)
  add_executable(kx_meshgen assets/meshgen/kx_meshgen.c)
  target_link_libraries(kx_meshgen PRIVATE m)
endif()

# Benchmarks (not tests).
file(GLOB KX_BENCH_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.c)
foreach(src ${KX_BENCH_SRC})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE kxapp)
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
endforeach()

enable_testing()
# Unit tests: every tests/test_*.c is one executable and one ctest.
file(GLOB KX_TEST_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${KX_TEST_SRC})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE kxapp)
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
