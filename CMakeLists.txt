cmake_minimum_required(VERSION 3.20)
project(wiresim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)

option(WIRESIM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(WIRESIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(WIRESIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WIRESIM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(WIRESIM_TSAN "Build with ThreadSanitizer (tools/test.sh builds only wiresim_thread_tests)" OFF)
if(WIRESIM_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(WIRESIM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "WIRESIM_FUZZ needs clang (CXX=clang++-14)")
endif()
# The fuzzer's libraries are checked by ASan and UBSan too, so WIRESIM_FUZZ implies them; one
# build may hold both the sanitized test suite and the fuzzer (tools/test.sh builds it so).
if(WIRESIM_SANITIZE OR WIRESIM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WIRESIM_FUZZ)
  # Every library is instrumented for coverage; the fuzz target itself links libFuzzer's main
  # (below), the tests do not.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# SUNDIALS: the Release build of tools/build_sundials.sh in .deps/sundials when present (Debian's
# own is built without optimization and runs wiresim about half as fast), else the system's.
set(WIRESIM_SUNDIALS_PREFIX "${CMAKE_CURRENT_SOURCE_DIR}/.deps/sundials" CACHE PATH
    "Prefix of the optimized SUNDIALS built by tools/build_sundials.sh")
set(_wiresim_sundials_config "${WIRESIM_SUNDIALS_PREFIX}/lib/cmake/sundials")
if(EXISTS "${_wiresim_sundials_config}/SUNDIALSConfig.cmake")
  set(SUNDIALS_DIR "${_wiresim_sundials_config}" CACHE PATH "" FORCE)
  find_package(SUNDIALS 6 REQUIRED CONFIG)
  message(STATUS "SUNDIALS: the optimized build in ${WIRESIM_SUNDIALS_PREFIX}")
else()
  if(SUNDIALS_DIR MATCHES "^${WIRESIM_SUNDIALS_PREFIX}")
    unset(SUNDIALS_DIR CACHE)  # the prefix was removed since the last configure
  endif()
  find_package(SUNDIALS REQUIRED)
  message(WARNING "SUNDIALS: no optimized build in ${WIRESIM_SUNDIALS_PREFIX}; using the system "
                  "library (${SUNDIALS_DIR}), which Debian builds without optimization. "
                  "tools/build_sundials.sh builds it (tools/install_deps.sh calls it).")
endif()
find_package(yaml-cpp REQUIRED)
# muparser: the static archive of tools/build_muparser.sh in .deps/muparser when present (Debian
# ships only a shared library, built with OpenMP; see "Start-up" below), else the system's.
set(WIRESIM_MUPARSER_PREFIX "${CMAKE_CURRENT_SOURCE_DIR}/.deps/muparser" CACHE PATH
    "Prefix of the static muparser built by tools/build_muparser.sh")
if(EXISTS "${WIRESIM_MUPARSER_PREFIX}/lib/cmake/muparser/muparserConfig.cmake")
  set(muparser_DIR "${WIRESIM_MUPARSER_PREFIX}/lib/cmake/muparser" CACHE PATH "" FORCE)
elseif(muparser_DIR MATCHES "^${WIRESIM_MUPARSER_PREFIX}")
  unset(muparser_DIR CACHE)  # the prefix was removed since the last configure
endif()
find_library(WIRESIM_LIBYAML yaml REQUIRED)  # libyaml-dev: the fast diagram parser
find_package(muparser REQUIRED)
find_package(CLI11 QUIET)
# SHA-256 (engine/sha256.cc) of the files a run read (run.yaml) and of a sweep's inputs
# (--resume): nettle, whose digest is a plain function call (OpenSSL's EVP loads its
# configuration on first use, a fifth of a whole `wiresim run`).
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
find_package(Threads REQUIRED)                    # a sweep's --jobs

# The engine: knows no block by name.
file(GLOB WIRESIM_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cc)
add_library(wiresim_engine STATIC ${WIRESIM_ENGINE_SOURCES})
target_include_directories(wiresim_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The record of a run (engine/run_record.cc) names the version.
set_source_files_properties(engine/run_record.cc PROPERTIES
  COMPILE_DEFINITIONS WIRESIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(wiresim_engine PUBLIC Eigen3::Eigen yaml-cpp muparser::muparser
                      SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
target_link_libraries(wiresim_engine PUBLIC PkgConfig::NETTLE Threads::Threads)  # sweeps
# KLU, CVODE's sparse direct solver (linear_solver: sparse), when SUNDIALS was built with it:
# only engine/sparse_linear_solver.cc sees its headers and the macro, so nothing else rebuilds.
if(TARGET SUNDIALS::sunlinsolklu_shared AND TARGET SUNDIALS::KLU)
  get_target_property(_wiresim_klu_include SUNDIALS::KLU INTERFACE_INCLUDE_DIRECTORIES)
  set_property(SOURCE engine/sparse_linear_solver.cc APPEND PROPERTY COMPILE_DEFINITIONS
               WIRESIM_HAVE_KLU=1)
  set_property(SOURCE engine/sparse_linear_solver.cc APPEND PROPERTY INCLUDE_DIRECTORIES
               ${_wiresim_klu_include})
  target_link_libraries(wiresim_engine PRIVATE $<LINK_ONLY:SUNDIALS::sunlinsolklu_shared>)
  message(STATUS "SUNDIALS: KLU found (linear_solver: sparse)")
else()
  message(STATUS "SUNDIALS: no KLU (linear_solver: sparse unavailable; libsuitesparse-dev)")
endif()

# Start-up (README, "Start-up and the whole process"): every shared library costs a whole
# process about 0.3-0.45 M instructions of loading and relocation, plus its page faults. So the
# engine links static archives where there are some: the optimized SUNDIALS (built
# position-independent), muparser from tools/build_muparser.sh (Debian has no archive of it),
# and, in executables only (Debian's archives are not position-independent, the Python module
# keeps the shared libraries), yaml-cpp, nettle and SuiteSparse's KLU. With every C++ library
# static, the wiresim executable takes the C++ runtime statically too and, where it can, libc
# and libm as well (static-pie, below).
option(WIRESIM_STATIC_DEPS "Link SUNDIALS, muparser, yaml-cpp and nettle from archives" ON)
if(WIRESIM_STATIC_DEPS)
  find_library(WIRESIM_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a)
  find_library(WIRESIM_NETTLE_ARCHIVE NAMES libnettle.a HINTS ${NETTLE_LIBRARY_DIRS})
  set(_wiresim_in_executable "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(_wiresim_libs wiresim_engine ${property})
    if(SUNDIALS_DIR MATCHES "^${WIRESIM_SUNDIALS_PREFIX}")
      # Not in a target that sets WIRESIM_SHARED_SUNDIALS: the benchmarks that swap in Debian's
      # stock library through LD_LIBRARY_PATH (bench/compare_stock.sh).
      list(TRANSFORM _wiresim_libs REPLACE "SUNDIALS::([a-z_]*)_shared"
           "$<IF:$<BOOL:$<TARGET_PROPERTY:WIRESIM_SHARED_SUNDIALS>>,SUNDIALS::\\1_shared,SUNDIALS::\\1_static>")
    endif()
    if(WIRESIM_YAML_CPP_ARCHIVE)
      list(TRANSFORM _wiresim_libs REPLACE "^yaml-cpp$"
           "$<IF:${_wiresim_in_executable},${WIRESIM_YAML_CPP_ARCHIVE},yaml-cpp>")
    endif()
    if(WIRESIM_NETTLE_ARCHIVE)
      list(TRANSFORM _wiresim_libs REPLACE "^PkgConfig::NETTLE$"
           "$<IF:${_wiresim_in_executable},${WIRESIM_NETTLE_ARCHIVE},PkgConfig::NETTLE>")
    endif()
    set_target_properties(wiresim_engine PROPERTIES ${property} "${_wiresim_libs}")
  endforeach()
  if(TARGET SUNDIALS::KLU)  # SuiteSparse's archives (KLU, AMD, COLAMD, BTF), in executables only
    get_target_property(_wiresim_klu SUNDIALS::KLU INTERFACE_LINK_LIBRARIES)
    set(_wiresim_klu_libs)
    foreach(lib IN LISTS _wiresim_klu)
      string(REGEX REPLACE "\\.so$" ".a" _wiresim_archive "${lib}")
      if(NOT _wiresim_archive STREQUAL lib AND EXISTS "${_wiresim_archive}")
        set(lib "$<IF:${_wiresim_in_executable},${_wiresim_archive},${lib}>")
      endif()
      list(APPEND _wiresim_klu_libs "${lib}")
    endforeach()
    set_target_properties(SUNDIALS::KLU PROPERTIES INTERFACE_LINK_LIBRARIES "${_wiresim_klu_libs}")
  endif()
  # CVODE's static linear solvers name the shared matrix libraries as their dependencies
  # (SUNDIALSTargets.cmake): the archives instead, so that an executable can link fully static.
  if(SUNDIALS_DIR MATCHES "^${WIRESIM_SUNDIALS_PREFIX}")
    foreach(solver sunlinsoldense sunlinsolband sunlinsolklu)
      if(TARGET SUNDIALS::${solver}_static)
        get_target_property(_wiresim_deps SUNDIALS::${solver}_static INTERFACE_LINK_LIBRARIES)
        list(TRANSFORM _wiresim_deps REPLACE "^SUNDIALS::([a-z_]*)_shared$" "SUNDIALS::\\1_static")
        set_target_properties(SUNDIALS::${solver}_static PROPERTIES
                              INTERFACE_LINK_LIBRARIES "${_wiresim_deps}")
      endif()
    endforeach()
  endif()
  get_target_property(_wiresim_muparser_type muparser::muparser TYPE)
  # Not under the sanitizers, whose runtimes replace parts of the C++ runtime (operator new).
  if(_wiresim_muparser_type STREQUAL "STATIC_LIBRARY" AND WIRESIM_YAML_CPP_ARCHIVE
     AND NOT WIRESIM_SANITIZE AND NOT WIRESIM_FUZZ AND NOT WIRESIM_TSAN)
    set(WIRESIM_STATIC_RUNTIME ON)
  endif()
  # The archives' headers: those of the imported targets they replace.
  target_include_directories(wiresim_engine SYSTEM PUBLIC ${NETTLE_INCLUDE_DIRS}
    $<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>)
endif()
# libyaml (engine/libyaml_parser.cc): its archive in executables, as yaml-cpp's above.
find_library(WIRESIM_LIBYAML_ARCHIVE NAMES libyaml.a)
if(WIRESIM_STATIC_DEPS AND WIRESIM_LIBYAML_ARCHIVE)
  target_link_libraries(wiresim_engine PRIVATE
    "$<IF:$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>,${WIRESIM_LIBYAML_ARCHIVE},${WIRESIM_LIBYAML}>")
else()
  target_link_libraries(wiresim_engine PRIVATE ${WIRESIM_LIBYAML})
endif()

# The block library: an OBJECT library so that every file's static registration is linked in.
# A new block is one file in blocks/; this glob picks it up.
file(GLOB WIRESIM_BLOCK_SOURCES CONFIGURE_DEPENDS blocks/*.cc)
add_library(wiresim_blocks OBJECT ${WIRESIM_BLOCK_SOURCES})
target_link_libraries(wiresim_blocks PUBLIC wiresim_engine)

# Analysis tools (linearization, LQR, transfer functions): engine-level numerics on Eigen alone,
# so that `wiresim run` loads no LAPACK, BLAS or Fortran runtime.
file(GLOB WIRESIM_ANALYSIS_SOURCES CONFIGURE_DEPENDS tools/analysis/*.cc)
add_library(wiresim_analysis STATIC ${WIRESIM_ANALYSIS_SOURCES})
target_link_libraries(wiresim_analysis PUBLIC wiresim_engine)

# The command-line tool. main.cc and sweep_mpi.cc are compiled per executable (the static
# wiresim and wiresim-mpi below differ there); the other files once, as an object library.
file(GLOB WIRESIM_CLI_SOURCES CONFIGURE_DEPENDS tools/cli/*.cc)
set(WIRESIM_CLI_MAIN_SOURCES tools/cli/main.cc tools/cli/sweep_mpi.cc)
list(REMOVE_ITEM WIRESIM_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/main.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/sweep_mpi.cc)
add_library(wiresim_cli OBJECT ${WIRESIM_CLI_SOURCES})
target_link_libraries(wiresim_cli PUBLIC wiresim_engine wiresim_analysis)
if(TARGET CLI11::CLI11)
  target_link_libraries(wiresim_cli PUBLIC CLI11::CLI11)
endif()
# `wiresim report` inlines tools/cli/web/ into its page: embed.cmake compiles the files in.
set(WIRESIM_WEB_FILES uplot/uPlot.iife.min.js uplot/uPlot.min.css report.js report.css)
set(WIRESIM_WEB_CC ${CMAKE_CURRENT_BINARY_DIR}/generated/web_assets.cc)
list(TRANSFORM WIRESIM_WEB_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/web/
     OUTPUT_VARIABLE WIRESIM_WEB_PATHS)
add_custom_command(OUTPUT ${WIRESIM_WEB_CC}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${WIRESIM_WEB_FILES}" -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/web
          -DOUT=${WIRESIM_WEB_CC} -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/web/embed.cmake
  DEPENDS ${WIRESIM_WEB_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/web/embed.cmake
  COMMENT "Embedding the report's web assets" VERBATIM)
target_sources(wiresim_cli PRIVATE ${WIRESIM_WEB_CC})
# `wiresim schema` writes JSON with nlohmann/json (header-only).
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(wiresim_cli PUBLIC nlohmann_json::nlohmann_json)
# `wiresim --version` prints the project's version above.
target_compile_definitions(wiresim_cli PUBLIC WIRESIM_VERSION="${PROJECT_VERSION}")

function(wiresim_cli_executable target)
  add_executable(${target} ${WIRESIM_CLI_MAIN_SOURCES})
  target_link_libraries(${target} PRIVATE wiresim_cli wiresim_blocks wiresim_engine
                        wiresim_analysis)
endfunction()

# MPI, optional: `mpirun -n K wiresim sweep` (tools/cli/sweep_mpi.cc) when CMake finds an MPI
# (Debian's libopenmpi-dev); without it the sweep runs on one machine (threads, --shard).
# Not in the sanitizer builds: Debian's OpenMPI is uninstrumented and keeps allocations to the
# end (LeakSanitizer would fail every mpirun test on them); MPI is tested in the Release build.
if(NOT WIRESIM_SANITIZE AND NOT WIRESIM_FUZZ AND NOT WIRESIM_TSAN)
  find_package(MPI COMPONENTS C QUIET)
endif()
# The MPI calls live in a module, which an executable loads only when a launcher started
# several ranks: no executable links MPI, so that no other command loads OpenMPI and the seven
# libraries it brings (tools/cli/mpi/mpi_ops.h).
function(wiresim_mpi_module_for target)
  if(NOT TARGET wiresim_mpi)
    add_library(wiresim_mpi MODULE tools/cli/mpi/mpi_module.c)
    target_include_directories(wiresim_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(wiresim_mpi PRIVATE MPI::MPI_C)
    set_target_properties(wiresim_mpi PROPERTIES PREFIX "" OUTPUT_NAME wiresim-mpi
                          C_VISIBILITY_PRESET hidden
                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  add_dependencies(${target} wiresim_mpi)
  target_compile_definitions(${target} PRIVATE WIRESIM_MPI_MODULE="wiresim-mpi.so")
  target_link_libraries(${target} PRIVATE ${CMAKE_DL_LIBS})
endfunction()

# A fully static wiresim (README, "Start-up and the whole process"): no dynamic loader, no
# libc.so or libm.so to map and relocate, 0.85x the CPU of a whole `wiresim run` linked
# against them. Static-pie, not -static: the executable keeps address-space randomization, and
# GCC gives it its unwind table's index (PT_GNU_EH_FRAME), where a -static program's first
# exception sorted all of its 10,000 frame descriptors (29 M instructions, 20 times a
# whole `wiresim --version`). Where every C++ library is an archive already and glibc's
# static-pie start files are installed (libc6-dev); not under the sanitizers. A static
# executable cannot load the MPI module (glibc's dlopen in a static program cannot load
# libmpi), so under an MPI launcher it runs `wiresim-mpi` beside it, the same program linked
# dynamically with the module (tools/cli/main.cc, tests/mpi_launch_test.cc).
option(WIRESIM_STATIC_EXECUTABLE "Link the wiresim executable static-pie" ON)
if(WIRESIM_STATIC_EXECUTABLE AND WIRESIM_STATIC_RUNTIME)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -static-pie)
  check_cxx_source_compiles("#include <cstdio>\nint main() { std::puts(\"\"); }"
                            WIRESIM_HAVE_STATIC_PIE)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
endif()
if(WIRESIM_STATIC_EXECUTABLE AND WIRESIM_STATIC_RUNTIME AND WIRESIM_HAVE_STATIC_PIE)
  wiresim_cli_executable(wiresim)
  target_link_options(wiresim PRIVATE -static-pie)
  if(MPI_C_FOUND)
    wiresim_cli_executable(wiresim_mpi_executable)
    set_target_properties(wiresim_mpi_executable PROPERTIES OUTPUT_NAME wiresim-mpi)
    target_link_options(wiresim_mpi_executable PRIVATE -static-libstdc++ -static-libgcc)
    wiresim_mpi_module_for(wiresim_mpi_executable)
    target_compile_definitions(wiresim PRIVATE WIRESIM_MPI_EXECUTABLE="wiresim-mpi")
    add_dependencies(wiresim wiresim_mpi_executable)
  endif()
else()
  wiresim_cli_executable(wiresim)
  if(WIRESIM_STATIC_RUNTIME)  # every C++ library is an archive: no shared C++ runtime either
    target_link_options(wiresim PRIVATE -static-libstdc++ -static-libgcc)
  endif()
  if(MPI_C_FOUND)
    wiresim_mpi_module_for(wiresim)
  endif()
endif()

if(WIRESIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(Threads REQUIRED)
  include(GoogleTest)
  file(GLOB WIRESIM_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cc)
  add_executable(wiresim_tests ${WIRESIM_TEST_SOURCES} tests/test_util.cc tests/block_harness.cc)
  target_link_libraries(wiresim_tests PRIVATE wiresim_blocks wiresim_engine wiresim_analysis
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(wiresim_tests PRIVATE
    WIRESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    WIRESIM_BINARY="$<TARGET_FILE:wiresim>")
  add_dependencies(wiresim_tests wiresim)
  if(TARGET wiresim_mpi_executable)  # tests/mpi_launch_test.cc
    target_compile_definitions(wiresim_tests PRIVATE
      WIRESIM_MPI_BINARY="$<TARGET_FILE:wiresim_mpi_executable>")
  endif()
  gtest_discover_tests(wiresim_tests DISCOVERY_TIMEOUT 60)
  # The thread tests: their own binary, so that the ThreadSanitizer leg builds only this.
  file(GLOB WIRESIM_THREAD_TEST_SOURCES CONFIGURE_DEPENDS tests/threads/*_test.cc)
  add_executable(wiresim_thread_tests ${WIRESIM_THREAD_TEST_SOURCES})
  target_link_libraries(wiresim_thread_tests PRIVATE wiresim_blocks wiresim_engine
                        GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(wiresim_thread_tests PRIVATE
    WIRESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(wiresim_thread_tests DISCOVERY_TIMEOUT 60)
endif()

# Python: Debian's interpreter, which sees Debian's python3-* packages (numpy, pytest, ...),
# for the bindings and for the Python-side checks.
find_program(WIRESIM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(WIRESIM_PYTHON3 NAMES python3)

# The Python bindings (python/), built when pybind11-dev and python3-dev are installed:
# build/python/wiresim is the package (PYTHONPATH=build/python; docs/python.md).
option(WIRESIM_PYTHON "Build the Python bindings when pybind11 is found" ON)
if(WIRESIM_PYTHON)
  set(PYTHON_EXECUTABLE ${WIRESIM_PYTHON3})
  find_package(pybind11 CONFIG QUIET)
endif()
# Not in the sanitizer and fuzzing builds: a sanitized module cannot be loaded into Debian's
# uninstrumented interpreter (the ASan runtime must come first in the process).
if(WIRESIM_PYTHON AND pybind11_FOUND AND NOT WIRESIM_SANITIZE AND NOT WIRESIM_TSAN
   AND NOT WIRESIM_FUZZ)
  # The engine's static libraries go into a shared module: position-independent code.
  set_target_properties(wiresim_engine wiresim_blocks wiresim_analysis PROPERTIES
                        POSITION_INDEPENDENT_CODE ON)
  pybind11_add_module(_wiresim python/wiresim_module.cc python/scope_memory.cc
                      python/run_facts.cc python/sweep_binding.cc)
  target_link_libraries(_wiresim PRIVATE wiresim_blocks wiresim_engine wiresim_analysis)
  set_target_properties(_wiresim PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR}/python/wiresim)
  foreach(module __init__ _results _sweep)
    configure_file(python/wiresim/${module}.py ${CMAKE_CURRENT_BINARY_DIR}/python/wiresim/${module}.py
                   COPYONLY)
  endforeach()
  if(WIRESIM_BUILD_TESTS)
    # One ctest per pytest file, so that ctest -j runs them side by side.
    foreach(suite wiresim events_and_sweeps docs_examples)
      add_test(NAME Python.${suite}
               COMMAND ${WIRESIM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/tests/run_pytest.py
                       ${CMAKE_CURRENT_SOURCE_DIR}/python/tests/test_${suite}.py)
      set_tests_properties(Python.${suite} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT
        "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}/python;WIRESIM_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR};WIRESIM_BINARY=$<TARGET_FILE:wiresim>")
    endforeach()
  endif()
endif()

if(WIRESIM_BUILD_TESTS)
  add_test(NAME SchemaValidation.RepositoryFilesAndWrongOnes
           COMMAND ${WIRESIM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/schema_validation.py
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(SchemaValidation.RepositoryFilesAndWrongOnes PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME Plot.Figure5PngAndSvgWithNoScript
           COMMAND ${WIRESIM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/plot_test.py
                   $<TARGET_FILE:wiresim> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Plot.Figure5PngAndSvgWithNoScript PROPERTIES SKIP_RETURN_CODE 77)
  # A real browser (chromium, headless) loads the report page; skipped where chromium is absent.
  add_test(NAME Report.PageLoadsAndDrawsEverySeriesInChromium
           COMMAND ${WIRESIM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/report_test.py
                   $<TARGET_FILE:wiresim> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Report.PageLoadsAndDrawsEverySeriesInChromium PROPERTIES
                       SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

if(WIRESIM_BUILD_BENCH)
  # The loops written by hand on CVODE (bench/hand_loops.cc), against the SUNDIALS found above.
  add_library(wiresim_bench_hand_loops STATIC bench/hand_loops.cc)
  target_include_directories(wiresim_bench_hand_loops PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wiresim_bench_hand_loops PUBLIC SUNDIALS::cvode_shared
                        SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
                        SUNDIALS::sunlinsoldense_shared)
  add_executable(hand_twbmr_loop bench/hand_twbmr_loop.cc)
  target_link_libraries(hand_twbmr_loop PRIVATE wiresim_bench_hand_loops)
  # The same program on Debian's stock shared CVODE and its headers: the program a user would
  # build today, for bench/compare_stock.sh.
  find_library(WIRESIM_STOCK_CVODE sundials_cvode NO_CMAKE_PATH NO_CMAKE_ENVIRONMENT_PATH)
  if(WIRESIM_STOCK_CVODE)
    add_executable(hand_twbmr_loop_stock bench/hand_twbmr_loop.cc bench/hand_loops.cc)
    target_include_directories(hand_twbmr_loop_stock PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(hand_twbmr_loop_stock PRIVATE ${WIRESIM_STOCK_CVODE} m)
  endif()
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(engine_overhead_bench bench/engine_overhead_bench.cc)
    # bench/compare_stock.sh runs it on Debian's stock CVODE through LD_LIBRARY_PATH.
    set_target_properties(engine_overhead_bench PROPERTIES WIRESIM_SHARED_SUNDIALS ON)
    target_link_libraries(engine_overhead_bench PRIVATE wiresim_blocks wiresim_engine
                          wiresim_bench_hand_loops benchmark::benchmark)
    target_compile_definitions(engine_overhead_bench PRIVATE
                               WIRESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    # One run inside a sweep (re-binding) against the hand-written loop (bench/sweep_run_bench.cc).
    add_executable(sweep_run_bench bench/sweep_run_bench.cc)
    target_link_libraries(sweep_run_bench PRIVATE wiresim_blocks wiresim_engine
                          wiresim_bench_hand_loops)
    target_compile_definitions(sweep_run_bench PRIVATE
                               WIRESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  # Compile time, memory and evaluation cost per block from 100 to 100,000 blocks.
  add_executable(scale_bench bench/scale_bench.cc)
  target_link_libraries(scale_bench PRIVATE wiresim_blocks wiresim_engine)
  # Loading + compiling one diagram file alone (bench/compile_bench.py runs two builds of it).
  add_executable(compile_bench bench/compile_bench.cc)
  target_link_libraries(compile_bench PRIVATE wiresim_blocks wiresim_engine)
endif()

if(WIRESIM_FUZZ)
  # tools/fuzz/run_fuzz.sh builds and runs it; tools/fuzz/make_corpus.sh makes its seeds.
  add_executable(diagram_fuzzer tools/fuzz/diagram_fuzzer.cc tools/cli/inspect_text.cc)
  target_link_libraries(diagram_fuzzer PRIVATE wiresim_blocks wiresim_engine)
  target_compile_definitions(diagram_fuzzer PRIVATE WIRESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_options(diagram_fuzzer PRIVATE -fsanitize=fuzzer)
  # The run phase too: compile, then run for a bounded amount of work (tools/fuzz/run_fuzzer.cc).
  add_executable(run_fuzzer tools/fuzz/run_fuzzer.cc tools/cli/inspect_text.cc)
  target_link_libraries(run_fuzzer PRIVATE wiresim_blocks wiresim_engine)
  target_compile_definitions(run_fuzzer PRIVATE WIRESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_options(run_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
# The fuzz regression corpus, replayed through the run-phase target without libFuzzer in every
# build with tests (tools/fuzz/corpus/: each input a crash, hang or wrong answer once found).
if(WIRESIM_BUILD_TESTS AND NOT WIRESIM_FUZZ)
  add_executable(fuzz_replay tools/fuzz/run_fuzzer.cc tools/fuzz/replay_main.cc
                 tools/cli/inspect_text.cc)
  target_link_libraries(fuzz_replay PRIVATE wiresim_blocks wiresim_engine)
  target_compile_definitions(fuzz_replay PRIVATE WIRESIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME Fuzz.ReplayRegressionCorpus
           COMMAND fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/tools/fuzz/corpus)
  set_tests_properties(Fuzz.ReplayRegressionCorpus PROPERTIES TIMEOUT 120)
endif()

# The MPI sweep test (tests/sweep_mpi_test.cc) runs `mpirun -n 2`; it skips, saying so, when
# CMake found no MPI.
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE AND TARGET wiresim_tests)
  target_compile_definitions(wiresim_tests PRIVATE WIRESIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
