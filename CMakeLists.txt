cmake_minimum_required(VERSION 3.16)
project(penumbra VERSION 0.1.0 LANGUAGES CXX)

# Options (all prefixed PENUMBRA_; listed in README.md).
option(PENUMBRA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PENUMBRA_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(PENUMBRA_USE_CCACHE "Use ccache when it is installed" ON)
option(PENUMBRA_BUILD_PYTHON "Build the Python module (nanobind; skipped when nanobind is not installed)" ON)
option(PENUMBRA_WITH_OPENEXR "OpenEXR irradiance images (libopenexr-dev; without it .exr output is refused)" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(PENUMBRA_USE_CCACHE)
  find_program(PENUMBRA_CCACHE ccache)
  if(PENUMBRA_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${PENUMBRA_CCACHE})
  endif()
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# MPFI: the bigfloat intervals of CGAL's algebraic curve kernel (arrangements of conic traces).
find_library(PENUMBRA_MPFI_LIBRARY mpfi)
find_path(PENUMBRA_MPFI_INCLUDE mpfi.h)
if(NOT PENUMBRA_MPFI_LIBRARY OR NOT PENUMBRA_MPFI_INCLUDE)
  message(FATAL_ERROR "penumbra needs MPFI (Debian: apt-get install libmpfi-dev; `make` installs it)")
endif()

# The library: one translation unit per concept (small units keep CGAL builds within memory and time).
add_library(penumbra_lib
  src/kernel.cpp
  src/json_tree.cpp
  src/polytope.cpp
  src/scene.cpp
  src/scene_io.cpp
  src/mesh_pieces.cpp
  src/separation.cpp
  src/view.cpp
  src/light_view.cpp
  src/discontinuity.cpp
  src/raster.cpp
  src/png.cpp
  src/files.cpp
  src/points_io.cpp
  src/half_planes.cpp
  src/generate.cpp
  src/progress.cpp
  src/skeleton.cpp
  src/skeleton_annotate.cpp
  src/skeleton_classical.cpp
  src/skeleton_eee.cpp
  src/skeleton_eee_coplanar.cpp
  src/skeleton_eeee.cpp
  src/skeleton_ev.cpp
  src/skeleton_filters.cpp
  src/skeleton_json.cpp
  src/skeleton_vertex_nodes.cpp
  src/skeleton_walk.cpp
  src/germs.cpp
  src/regions.cpp
  src/traces.cpp
  src/reach.cpp
  src/arc_traits.cpp
  src/arc_curves.cpp
  src/arrangements.cpp
  src/shadows.cpp
  src/shadows_json.cpp
  src/shadows_drawing.cpp
  src/pipeline.cpp
  src/locate.cpp
  src/drawing.cpp
  src/irradiance.cpp
  src/irradiance_image.cpp
  src/exr.cpp
)
target_include_directories(penumbra_lib PUBLIC include PRIVATE src)
target_link_libraries(penumbra_lib PUBLIC CGAL::CGAL PNG::PNG Threads::Threads nlohmann_json::nlohmann_json ${PENUMBRA_MPFI_LIBRARY})
target_compile_definitions(penumbra_lib PUBLIC CGAL_USE_MPFI)
target_compile_options(penumbra_lib PRIVATE -Wall -Wextra)
if(PENUMBRA_WITH_OPENEXR)
  find_package(OpenEXR CONFIG QUIET)
  if(OpenEXR_FOUND)
    target_link_libraries(penumbra_lib PRIVATE OpenEXR::OpenEXR)
    target_compile_definitions(penumbra_lib PRIVATE PENUMBRA_HAVE_OPENEXR)
  else()
    message(WARNING "OpenEXR not found (Debian: apt-get install libopenexr-dev; `make` installs it): .exr output is refused")
  endif()
endif()
# Interval filters need the compiler to respect rounding modes.
target_compile_options(penumbra_lib PUBLIC -frounding-math)

add_executable(penumbra src/cli/main.cpp)
target_link_libraries(penumbra PRIVATE penumbra_lib)
set_target_properties(penumbra PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Python module `penumbra` (src/python/module.cpp), built with nanobind from PyPI
# (`make` installs it with pip); build/python/penumbra.*.so.
set(PENUMBRA_PYTHON_MODULE OFF)
if(PENUMBRA_BUILD_PYTHON)
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_VARIABLE PENUMBRA_NANOBIND_DIR
                    OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE PENUMBRA_NANOBIND_RC ERROR_QUIET)
    if(PENUMBRA_NANOBIND_RC EQUAL 0)
      list(APPEND CMAKE_PREFIX_PATH "${PENUMBRA_NANOBIND_DIR}")
      find_package(nanobind CONFIG)
    endif()
  endif()
  if(nanobind_FOUND)
    set_target_properties(penumbra_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
    nanobind_add_module(penumbra_python NB_STATIC src/python/module.cpp)
    target_link_libraries(penumbra_python PRIVATE penumbra_lib)
    # The package penumbra (python/penumbra/__init__.py) around the compiled penumbra._core, with
    # the tools as submodules: build/python/penumbra/ here (PYTHONPATH=build/python), the wheel's
    # penumbra/ under `pip install .` (pyproject.toml, scikit-build-core).
    set_target_properties(penumbra_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/penumbra)
    set(PENUMBRA_PACKAGE_FILES
      "python/penumbra/__init__.py=__init__.py" "python/sweep.py=sweep.py" "python/show_result.py=show_result.py"
      "python/figure_io.py=figure_io.py" "python/plot_benchmarks.py=plot_benchmarks.py"
      "python/plot_experiments.py=plot_experiments.py" "python/mitsuba/render_scene.py=mitsuba_check.py")
    foreach(pair ${PENUMBRA_PACKAGE_FILES})
      string(REPLACE "=" ";" pair "${pair}")
      list(GET pair 0 from)
      list(GET pair 1 to)
      configure_file(${from} ${CMAKE_BINARY_DIR}/python/penumbra/${to} COPYONLY)
      if(SKBUILD)
        install(FILES ${from} DESTINATION penumbra RENAME ${to})
      endif()
    endforeach()
    if(SKBUILD)
      install(TARGETS penumbra_python LIBRARY DESTINATION penumbra)
      install(TARGETS penumbra RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})  # the CLI, beside the console scripts
    endif()
    set(PENUMBRA_PYTHON_MODULE ON)
    message(STATUS "penumbra: Python module: ${CMAKE_BINARY_DIR}/python (nanobind ${nanobind_VERSION})")
  else()
    message(STATUS "penumbra: Python module not built: nanobind not found (python3 -m pip install nanobind)")
  endif()
endif()

if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(PENUMBRA_TESTS kernel_test scene_test scene_io_test view_test raster_test generate_test skeleton_test germs_test regions_test traces_test arc_traits_test arrangements_test shadows_test drawing_test cli_test pipeline_test)
  list(APPEND PENUMBRA_TESTS irradiance_test irradiance_image_test separation_test)
  list(APPEND PENUMBRA_TESTS hardening_test cli_hardening_test)
  list(APPEND PENUMBRA_TESTS box_index_test locate_test classical_test lower_dimensional_test discontinuity_test
       skeleton_culling_test mesh_pieces_test real_families_test)
  foreach(t ${PENUMBRA_TESTS})
    add_executable(${t} tests/${t}.cpp tests/test_support.cpp)
    if(t STREQUAL "classical_test")
      target_sources(${t} PRIVATE tests/classical_brute.cpp)
    endif()
    if(t STREQUAL "shadows_test" OR t STREQUAL "real_families_test" OR t STREQUAL "lower_dimensional_test")
      target_sources(${t} PRIVATE tests/shadow_checks.cpp)
    endif()
    if(PENUMBRA_SANITIZE)
      # Tests with large sweeps run a subset under the sanitizers (3-5x slower).
      target_compile_definitions(${t} PRIVATE PENUMBRA_SANITIZE_BUILD=1)
    endif()
    target_link_libraries(${t} PRIVATE penumbra_lib GTest::gtest_main)
    target_include_directories(${t} PRIVATE tests src)
    target_compile_definitions(${t} PRIVATE
      PENUMBRA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
      PENUMBRA_BINARY="$<TARGET_FILE:penumbra>")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
  add_dependencies(cli_test penumbra)
  add_dependencies(cli_hardening_test penumbra)
  add_dependencies(discontinuity_test penumbra)
  # The Python tools (python/): matplotlib pictures of result.json and of benchmark CSV.
  find_program(PENUMBRA_PYTHON3 python3)
  if(PENUMBRA_PYTHON3)
    add_test(NAME python_tools COMMAND bash ${CMAKE_SOURCE_DIR}/tools/python-tests.sh test_tools.py matplotlib numpy)
    set_tests_properties(python_tools PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
    # The Dask sweep runner (python/sweep.py) on a 2-worker LocalCluster, against this build's CLI.
    # Not under the sanitizers: its memory-limit test caps the address space (RLIMIT_AS), which
    # AddressSanitizer's shadow memory cannot live in.
    if(NOT PENUMBRA_SANITIZE)
      add_test(NAME python_sweep COMMAND bash ${CMAKE_SOURCE_DIR}/tools/python-tests.sh test_sweep.py dask.distributed pandas pyarrow)
      set_tests_properties(python_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT
        "PENUMBRA_BINARY=$<TARGET_FILE:penumbra>")
      # The paper's Figures 4 and 5 (python/paper_figures.py --quick) against Mitsuba 3.
      add_test(NAME python_figures COMMAND bash ${CMAKE_SOURCE_DIR}/tools/python-tests.sh test_figures.py
               matplotlib numpy scipy PIL mitsuba)
      set_tests_properties(python_figures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 ENVIRONMENT
        "PENUMBRA_BINARY=$<TARGET_FILE:penumbra>")
    endif()
  endif()
  if(PENUMBRA_PYTHON_MODULE AND NOT PENUMBRA_SANITIZE)
    # `pip install .` into a fresh venv (scikit-build-core), then tests/python/test_module.py against
    # the installed package and its `penumbra` tool (tools/python-package-test.sh).
    add_test(NAME python_package COMMAND bash ${CMAKE_SOURCE_DIR}/tools/python-package-test.sh ${CMAKE_BINARY_DIR}/package-venv)
    set_tests_properties(python_package PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 2400 RUN_SERIAL TRUE)
  endif()
  if(PENUMBRA_PYTHON_MODULE)
    add_test(NAME python_module COMMAND ${Python_EXECUTABLE} -m unittest discover -s ${CMAKE_SOURCE_DIR}/tests/python -v)
    set_tests_properties(python_module PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PENUMBRA_BINARY=$<TARGET_FILE:penumbra>;PENUMBRA_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data")
  endif()
endif()

if(PENUMBRA_BUILD_BENCH)
  # The commit of each build, refreshed at every build (not only at configure time).
  set(PENUMBRA_GENERATED ${CMAKE_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${PENUMBRA_GENERATED})
  add_custom_target(penumbra_commit_header
    COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${PENUMBRA_GENERATED}/penumbra_commit.h
            -P ${CMAKE_SOURCE_DIR}/cmake/commit_header.cmake
    BYPRODUCTS ${PENUMBRA_GENERATED}/penumbra_commit.h
    COMMENT "penumbra: commit of this build")
  add_executable(classify_bench bench/classify_bench.cpp)
  target_include_directories(classify_bench PRIVATE ${PENUMBRA_GENERATED})
  add_dependencies(classify_bench penumbra_commit_header)
  add_executable(skeleton_bench bench/skeleton_bench.cpp)
  target_link_libraries(skeleton_bench PRIVATE penumbra_lib)
  target_include_directories(skeleton_bench PRIVATE ${PENUMBRA_GENERATED})
  add_dependencies(skeleton_bench penumbra_commit_header)
  set_target_properties(skeleton_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_executable(shadows_bench bench/shadows_bench.cpp)
  target_link_libraries(shadows_bench PRIVATE penumbra_lib)
  target_include_directories(shadows_bench PRIVATE ${PENUMBRA_GENERATED})
  add_dependencies(shadows_bench penumbra_commit_header)
  set_target_properties(shadows_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_link_libraries(classify_bench PRIVATE penumbra_lib)
  set_target_properties(classify_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  # The classical count alone (its phases); it calls the library's private classical_counts.
  add_executable(classical_bench bench/classical_bench.cpp)
  target_link_libraries(classical_bench PRIVATE penumbra_lib)
  target_include_directories(classical_bench PRIVATE ${PENUMBRA_GENERATED} src)
  add_dependencies(classical_bench penumbra_commit_header)
  set_target_properties(classical_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  # gain3 (b) under the readings of issue 17 item 3 (measurements only).
  add_executable(gain3_readings bench/gain3_readings.cpp)
  target_link_libraries(gain3_readings PRIVATE penumbra_lib)
  target_include_directories(gain3_readings PRIVATE ${PENUMBRA_GENERATED})
  add_dependencies(gain3_readings penumbra_commit_header)
  set_target_properties(gain3_readings PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_executable(irradiance_bench bench/irradiance_bench.cpp)
  target_link_libraries(irradiance_bench PRIVATE penumbra_lib)
  target_include_directories(irradiance_bench PRIVATE ${PENUMBRA_GENERATED})
  add_dependencies(irradiance_bench penumbra_commit_header)
  set_target_properties(irradiance_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()

# --- Sanitizers and fuzzing (docs/reliability.md) ---
# PENUMBRA_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer on everything built here (library,
# tool, tests, benchmarks), compile and link; UB findings abort (-fno-sanitize-recover), so a finding
# fails its test. `make test-sanitize` builds this into build-sanitize/ and runs ctest there.
# PENUMBRA_BUILD_FUZZ: the libFuzzer targets of tests/fuzz/ (needs clang with -fsanitize=fuzzer:
# Debian's clang and libclang-rt-14-dev, which `make fuzz` installs); they are built with ASan and
# UBSan too, and the library with -fsanitize=fuzzer-no-link for coverage.
option(PENUMBRA_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PENUMBRA_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz/ (clang)" OFF)
if(PENUMBRA_SANITIZE OR PENUMBRA_BUILD_FUZZ)
  # CMAKE_<LANG>_FLAGS are read at the end of this file, so these reach every target above.
  # -fno-sanitize=vptr: CGAL's arrangement DCEL allocates its nodes as CGAL::Arr_face<...>,
  # Arr_halfedge<...> and its handles static_cast them to the arrangement's derived Face/Halfedge
  # types, by design; the vptr check reports that at every use of a handle, in CGAL's headers
  # (Arrangement_2_iterators.h:293, :340) and in penumbra's calls through handles
  # (src/arrangements.cpp:380), which made 35 tests fail on 2026-12-17 (docs/reliability.md).
  set(PENUMBRA_SANITIZER_FLAGS "-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined -fno-omit-frame-pointer")
  if(PENUMBRA_BUILD_FUZZ)
    string(APPEND PENUMBRA_SANITIZER_FLAGS " -fsanitize=fuzzer-no-link")
  endif()
  string(APPEND CMAKE_CXX_FLAGS " ${PENUMBRA_SANITIZER_FLAGS}")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " ${PENUMBRA_SANITIZER_FLAGS}")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " ${PENUMBRA_SANITIZER_FLAGS}")
  string(APPEND CMAKE_MODULE_LINKER_FLAGS " ${PENUMBRA_SANITIZER_FLAGS}")
endif()
if(PENUMBRA_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PENUMBRA_BUILD_FUZZ needs clang (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++ (`make fuzz` does it)")
  endif()
  # The targets reach only the readers and the validation of scenes: they link these units of the
  # library, built once more with coverage instrumentation (a short clang build: none of the
  # arrangement code). A fuzz target that fails to link after a change needs its unit added here.
  add_library(penumbra_fuzz_lib STATIC
    src/kernel.cpp src/json_tree.cpp src/polytope.cpp src/scene.cpp src/scene_io.cpp src/mesh_pieces.cpp src/separation.cpp
    src/points_io.cpp)
  target_include_directories(penumbra_fuzz_lib PUBLIC include PRIVATE src)
  target_link_libraries(penumbra_fuzz_lib PUBLIC CGAL::CGAL Threads::Threads nlohmann_json::nlohmann_json)
  target_compile_options(penumbra_fuzz_lib PUBLIC -frounding-math)
  # scene_fuzz: parse_scene on the bytes, then validate_scene and general_position_report;
  # mesh_fuzz: the bytes as a mesh file (.off, .obj, .ply, .stl) read through a scene;
  # number_fuzz: parse_rational; points_fuzz: read_points (the points files of classify).
  foreach(f scene_fuzz mesh_fuzz number_fuzz points_fuzz)
    add_executable(${f} tests/fuzz/${f}.cpp)
    target_link_libraries(${f} PRIVATE penumbra_fuzz_lib)
    target_link_options(${f} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${f} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
endif()
