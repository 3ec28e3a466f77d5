# libFuzzer targets (configure with clang and -DKX_FUZZ=ON; scripts/fuzz.sh
# does it in build-fuzz).  The sources of physics/, io/ and sessions/ are
# compiled a second time here with coverage instrumentation
# (-fsanitize=fuzzer-no-link) and ASan+UBSan, so the fuzzers see inside
# them; assimp, libyaml and Bullet are the system's, uninstrumented.  The
# layers above (render, report, app) are not taken: the fuzzers need none
# of their libraries.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KX_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang "
                      "-DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does)")
endif()

set(KX_FZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                -fno-omit-frame-pointer -g)
set(KX_FZ_LIB_FLAGS ${KX_FZ_FLAGS} -fsanitize=fuzzer-no-link)

add_library(kxfz_physics STATIC ${KX_PHYSICS_SRC})
target_include_directories(kxfz_physics PUBLIC ${CMAKE_SOURCE_DIR}/physics)
target_link_libraries(kxfz_physics PUBLIC PkgConfig::BULLET m)
target_compile_options(kxfz_physics PRIVATE ${KX_FZ_LIB_FLAGS})

add_library(kxfz_io STATIC ${KX_IO_SRC})
target_include_directories(kxfz_io PUBLIC ${CMAKE_SOURCE_DIR}/io)
# assimp linked here (not only dlopen'd as in kneexo): kx_fuzz_assimp.cpp
# interposes its assertion handler; io's dlopen then finds it loaded.
target_link_libraries(kxfz_io PUBLIC kxfz_physics PkgConfig::YAML PkgConfig::ASSIMP PkgConfig::PNG
  ${CMAKE_DL_LIBS})
target_compile_definitions(kxfz_io PUBLIC
  KX_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets"
  KX_VERSION="${PROJECT_VERSION}"
  PRIVATE KX_ASSIMP_SONAME="libassimp.so.${KX_ASSIMP_MAJOR}"
  KX_ASSIMP_VERSION="${ASSIMP_VERSION}")
target_compile_options(kxfz_io PRIVATE ${KX_FZ_LIB_FLAGS})

add_library(kxfz_sessions STATIC ${KX_SESSIONS_SRC})
target_include_directories(kxfz_sessions PUBLIC ${CMAKE_SOURCE_DIR}/sessions)
target_link_libraries(kxfz_sessions PUBLIC kxfz_io PkgConfig::CJSON)
target_compile_options(kxfz_sessions PRIVATE ${KX_FZ_LIB_FLAGS})

# studies: the --set override and study-file parsers (fuzz_study)
add_library(kxfz_studies STATIC ${KX_STUDIES_SRC})
target_include_directories(kxfz_studies PUBLIC ${CMAKE_SOURCE_DIR}/studies)
target_link_libraries(kxfz_studies PUBLIC kxfz_sessions PkgConfig::YAML PkgConfig::CJSON
  PkgConfig::SQLITE m)
target_compile_definitions(kxfz_studies PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(kxfz_studies PRIVATE ${KX_FZ_LIB_FLAGS})

add_library(kxfz_app STATIC ${CMAKE_CURRENT_SOURCE_DIR}/kx_fuzz_util.c)
target_include_directories(kxfz_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kxfz_app PUBLIC kxfz_sessions kxfz_io kxfz_physics)
target_compile_options(kxfz_app PRIVATE ${KX_FZ_LIB_FLAGS})
# kx_fuzz_util.c uses mkdtemp
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kx_fuzz_util.c
  PROPERTIES COMPILE_DEFINITIONS _POSIX_C_SOURCE=200809L)

set(KX_FUZZ_TARGETS fuzz_script fuzz_model_file fuzz_mesh_load fuzz_mesh_check fuzz_gait_csv
    fuzz_study)
foreach(name ${KX_FUZZ_TARGETS})
  if(name STREQUAL "fuzz_mesh_load")
    add_executable(${name} ${name}.c kx_fuzz_assimp.cpp)
  else()
    add_executable(${name} ${name}.c)
  endif()
  target_link_libraries(${name} PRIVATE kxfz_app)
  if(name STREQUAL "fuzz_study")
    target_link_libraries(${name} PRIVATE kxfz_studies)
  endif()
  target_compile_options(${name} PRIVATE ${KX_FZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
endforeach()
add_custom_target(kx_fuzz DEPENDS ${KX_FUZZ_TARGETS})
