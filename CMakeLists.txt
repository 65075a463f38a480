cmake_minimum_required(VERSION 3.20)
project(millsense VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(MILLSENSE_NATIVE "Optimise for the build machine (-march=native)" ON)
option(MILLSENSE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MILLSENSE_TESTS "Build the test suite" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3")
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# The pair kernel's 4-double vectors (src/dem/lanes.hpp) are passed by value
# between inline functions; without -march=native (the sanitizer build) GCC
# notes that such a signature's ABI differs with AVX. Every such function is
# inline in one binary built with one set of flags, so no call crosses the ABI.
add_compile_options(-Wno-psabi)
# Floating-point contraction stays as GCC sets it for gnu++20 (fused
# multiply-adds on this x86-64): -ffp-contract=off cost 10-15 % of the step
# in interleaved runs (docs/performance.md), and there is no separately
# vectorised path whose bits must match a scalar one. Every loop has one code
# path for any thread count, so runs stay bitwise reproducible; a future SIMD
# kernel with a scalar tail must fix contraction first (issue 17, item 4).
if(MILLSENSE_NATIVE AND NOT MILLSENSE_SANITIZE)
  add_compile_options(-march=native)
endif()
if(MILLSENSE_SANITIZE)
  # -Wmaybe-uninitialized: GCC 12 at -O1 with ASan reports std::function
  # inside libstdc++'s <regex> (tests/io/test_writers.cpp), a known false positive
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -O1 -g -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Optional: with MPI, `mpirun -n K millsense sweep` shares the cases among the ranks.
set(MPI_CXX_SKIP_MPICXX ON) # the C API is all we use
find_package(MPI COMPONENTS CXX QUIET)

# One static library per module; the dependency arrows are the architecture:
#   common <- dem <- mill <- sensors ; mill <- io ; sensors, io <- run <- sweep <- cli ;
#   common <- analysis
function(millsense_module name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(ms_${name} STATIC ${srcs})
  target_include_directories(ms_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(ms_${name} PUBLIC ${ARGN})
endfunction()

configure_file(${CMAKE_SOURCE_DIR}/src/common/version.hpp.in ${CMAKE_BINARY_DIR}/generated/common/version.hpp @ONLY)
# The git commit of every build, for the results' provenance (cmake/commit.cmake).
add_custom_target(millsense_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/common/commit.hpp
          "-DFLAGS=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} native=${MILLSENSE_NATIVE}"
          -P ${CMAKE_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/common/commit.hpp
  COMMENT "millsense: recording the git commit")
file(GLOB common_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/common/*.cpp)
add_library(ms_common STATIC ${common_srcs})
add_dependencies(ms_common millsense_commit)
target_include_directories(ms_common PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ms_common PUBLIC fmt::fmt nlohmann_json::nlohmann_json)

millsense_module(dem ms_common OpenMP::OpenMP_CXX)
millsense_module(mill ms_dem)
millsense_module(analysis ms_common nlohmann_json::nlohmann_json)
millsense_module(io ms_dem ms_mill tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
millsense_module(sensors ms_dem ms_mill)
millsense_module(run ms_sensors ms_io ms_mill ms_dem)
millsense_module(sweep ms_run ms_analysis ms_io)
if(MPI_CXX_FOUND)
  target_link_libraries(ms_sweep PUBLIC MPI::MPI_CXX)
  target_compile_definitions(ms_sweep PRIVATE MILLSENSE_HAVE_MPI)
endif()

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(millsense ${cli_srcs})
target_link_libraries(millsense PRIVATE ms_sweep ms_run ms_sensors ms_analysis ms_io ms_mill ms_dem CLI11::CLI11)

if(MILLSENSE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One test executable per module, linked only to what that module needs, so
  # a module can be built and tested while another is half-written.
  set(test_libs_dem ms_dem)
  set(test_libs_mill ms_mill ms_analysis) # analysis: the face conventions shared with the mesh
  set(test_libs_analysis ms_analysis)
  set(test_libs_io ms_io)
  set(test_libs_sensors ms_sensors ms_run)
  set(test_libs_run ms_run)
  set(test_libs_e2e ms_run ms_analysis ms_io nlohmann_json::nlohmann_json)
  set(test_libs_sweep ms_sweep nlohmann_json::nlohmann_json)
  foreach(mod dem mill analysis io sensors run e2e sweep)
    file(GLOB tsrcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${mod}/*.cpp)
    if(tsrcs)
      add_executable(test_${mod} ${tsrcs})
      target_link_libraries(test_${mod} PRIVATE ${test_libs_${mod}} GTest::gtest_main)
      target_compile_definitions(test_${mod} PRIVATE MILLSENSE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
      if(mod STREQUAL "e2e")
        # One simulated + analysed run of the reduced case, made once by a ctest
        # fixture and read by every end-to-end test.
        set(e2e_dir ${CMAKE_BINARY_DIR}/e2e-quick)
        target_compile_definitions(test_${mod} PRIVATE MILLSENSE_BINARY="$<TARGET_FILE:millsense>"
                                   MILLSENSE_E2E_DIR="${e2e_dir}")
        add_dependencies(test_${mod} millsense)
        add_test(NAME e2e_quick_run
                 COMMAND sh -c "$<TARGET_FILE:millsense> simulate ${CMAKE_SOURCE_DIR}/cases/quick.toml --out ${e2e_dir} --force --quiet && $<TARGET_FILE:millsense> analyze ${e2e_dir}")
        set_tests_properties(e2e_quick_run PROPERTIES FIXTURES_SETUP quick_run LABELS e2e TIMEOUT 900)
        gtest_discover_tests(test_${mod} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${mod} FIXTURES_REQUIRED quick_run
                             ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
      else()
        # ctest runs tests side by side: OpenMP threads spinning at barriers
        # would take the cores of the other tests (a 2-thread test ran 30x slower)
        gtest_discover_tests(test_${mod} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${mod}
                             ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
      endif()
    endif()
  endforeach()
  if(TARGET test_sweep)
    # the sweep tests run the millsense binary (and mpiexec when MPI was found)
    target_compile_definitions(test_sweep PRIVATE MILLSENSE_BINARY="$<TARGET_FILE:millsense>")
    add_dependencies(test_sweep millsense)
    if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
      target_compile_definitions(test_sweep PRIVATE MILLSENSE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    endif()
  endif()
endif()

# ---- Fuzzing (docs/fuzzing.md; scripts/fuzz.sh) and validation tests --------
# The validation tests in tests/io also read signal files with the analysis
# reader, so test_io links ms_analysis (which depends on ms_common only).
if(MILLSENSE_TESTS AND TARGET test_io)
  target_link_libraries(test_io PRIVATE ms_analysis)
endif()
option(MILLSENSE_FUZZ "Build the libFuzzer targets (clang++ only)" OFF)
if(MILLSENSE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MILLSENSE_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # The libraries get coverage instrumentation and the sanitizers; only the
  # fuzz executables link libFuzzer's main.
  set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                 -fno-omit-frame-pointer -g -O1)
  foreach(lib ms_common ms_dem ms_mill ms_analysis ms_io ms_sensors)
    target_compile_options(${lib} PRIVATE ${fuzz_flags})
  endforeach()
  target_link_options(millsense PRIVATE -fsanitize=address,undefined) # so `all` links too
  foreach(target case_parser stl_reader io_csv analysis_csv)
    add_executable(fuzz_${target} ${CMAKE_SOURCE_DIR}/fuzz/fuzz_${target}.cpp)
    target_compile_options(fuzz_${target} PRIVATE ${fuzz_flags})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${target} PRIVATE ms_io ms_analysis ms_dem)
  endforeach()
endif()

# ---- Report (`millsense report`, docs/report.md) ------------------------------
# The plotting script is Python 3 + matplotlib + numpy (Debian packages). Its
# files are copied next to the executable (build/report/) at configure time,
# and the source path is compiled in as a fallback. The interpreter is the
# first of /usr/bin/python3, python3 that imports matplotlib and numpy (a
# pyenv or venv python3 first on PATH usually lacks Debian's packages).
file(GLOB report_py CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/report/*.py)
foreach(f ${report_py})
  get_filename_component(report_name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/report/${report_name} COPYONLY)
endforeach()
install(FILES ${report_py} DESTINATION share/millsense/report)
# the report reads its tables through the Python package (python/millsense), copied beside it
file(GLOB package_py CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/millsense/*.py)
foreach(f ${package_py})
  get_filename_component(package_name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/report/millsense/${package_name} COPYONLY)
endforeach()
install(FILES ${package_py} DESTINATION share/millsense/report/millsense)
if(NOT MILLSENSE_PYTHON)
  set(report_python python3)
  foreach(candidate /usr/bin/python3 python3)
    execute_process(COMMAND ${candidate} -c "import matplotlib, numpy" RESULT_VARIABLE report_rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(report_rc EQUAL 0)
      set(report_python ${candidate})
      break()
    endif()
  endforeach()
  if(NOT report_rc EQUAL 0)
    message(STATUS "report: no Python 3 with matplotlib and numpy found (apt-get install python3-matplotlib)")
  endif()
else()
  set(report_python ${MILLSENSE_PYTHON})
endif()
target_compile_definitions(millsense PRIVATE
  MILLSENSE_REPORT_SCRIPT_SOURCE="${CMAKE_SOURCE_DIR}/src/report/millsense_report.py"
  MILLSENSE_PYTHON_DEFAULT="${report_python}")
if(MILLSENSE_TESTS)
  # one ctest per test method of test_report.py, read from the file (a new test cannot be left out)
  set(report_tests_py ${CMAKE_SOURCE_DIR}/tests/report/test_report.py)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${report_tests_py})
  file(STRINGS ${report_tests_py} report_test_lines REGEX "^    def test_[a-z0-9_]+\\(self\\)")
  set(report_tests "")
  foreach(line ${report_test_lines})
    string(REGEX REPLACE "^    def test_([a-z0-9_]+)\\(self\\).*" "\\1" t "${line}")
    list(APPEND report_tests ${t})
  endforeach()
  foreach(t ${report_tests})
    add_test(NAME report.${t}
             COMMAND ${report_python} ${CMAKE_SOURCE_DIR}/tests/report/test_report.py
                     --millsense $<TARGET_FILE:millsense> ReportTest.test_${t})
    set_tests_properties(report.${t} PROPERTIES LABELS report TIMEOUT 120 SKIP_RETURN_CODE 77)
  endforeach()
  # the Python package (python/millsense) on the quick run and the results kept in docs/results
  add_test(NAME python.package COMMAND ${report_python} ${CMAKE_SOURCE_DIR}/tests/python/test_package.py)
  set_tests_properties(python.package PROPERTIES LABELS python TIMEOUT 120
                       ENVIRONMENT MILLSENSE_PY_RUN=${CMAKE_BINARY_DIR}/e2e-quick)
  if(TEST e2e_quick_run)
    set_tests_properties(python.package PROPERTIES FIXTURES_REQUIRED quick_run)
  endif()
  # scripts/paraview-mill.py under Debian's pvpython (packages paraview, xvfb: .ci/run installs them)
  find_program(PVPYTHON pvpython)
  find_program(XVFB_RUN xvfb-run)
  if(PVPYTHON AND XVFB_RUN AND TEST e2e_quick_run)
    add_test(NAME paraview.script
             COMMAND ${report_python} ${CMAKE_SOURCE_DIR}/tests/paraview/test_paraview_script.py
                     ${CMAKE_BINARY_DIR}/e2e-quick)
    set_tests_properties(paraview.script PROPERTIES LABELS paraview TIMEOUT 300 FIXTURES_REQUIRED quick_run)
  else()
    message(STATUS "paraview.script test not registered: needs pvpython and xvfb-run (apt-get install paraview xvfb)")
  endif()
  if(TEST e2e_quick_run) # a copy of the end-to-end run of the reduced case, when it is built
    set_tests_properties(report.real_run PROPERTIES FIXTURES_REQUIRED quick_run
                         ENVIRONMENT MILLSENSE_REPORT_REAL_RUN=${CMAKE_BINARY_DIR}/e2e-quick)
  endif()
endif()
