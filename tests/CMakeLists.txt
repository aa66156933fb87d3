find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)

# One runner holds every suite (one Boost.Test main keeps the build short on two cores); CTest
# registers each suite as its own test so failures are reported per suite.
file(GLOB_RECURSE MOLSPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(molsph_tests test_main.cpp ${MOLSPH_TEST_SOURCES})
target_link_libraries(molsph_tests PRIVATE molsph_core molsph_warnings Boost::unit_test_framework)
target_compile_definitions(molsph_tests PRIVATE BOOST_TEST_DYN_LINK
  MOLSPH_BINARY="$<TARGET_FILE:molsph>" MOLSPH_PYTHON="${MOLSPH_PYTHON}")
add_dependencies(molsph_tests molsph)
# The rank suite (driver/ranks_test.cpp) runs `mpirun -n N molsph` when molsph has MPI.
if(MOLSPH_HAVE_MPI)
  target_compile_definitions(molsph_tests PRIVATE MOLSPH_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# The test runner's own code (the checks, not the library it tests) at another optimisation level:
# the sanitizers preset sets -O1. Its translation units were two thirds of that preset's compile
# time (about 500 of 890 s on two cores); one measured (scene/dam_break_runs_test.cpp, without the
# precompiled header): 20.5 s of CPU at -O2, 13.2 s at -O1. The physics the tests run is in
# molsph_core, which keeps the preset's -O2. Given after the configuration's flags, it wins.
set(MOLSPH_TEST_RUNNER_OPTIMISATION "" CACHE STRING "Optimisation flag for the test runner's own sources (e.g. -O1)")
if(MOLSPH_TEST_RUNNER_OPTIMISATION)
  target_compile_options(molsph_tests PRIVATE ${MOLSPH_TEST_RUNNER_OPTIMISATION})
endif()
if(MOLSPH_PCH)
  # Boost.Test's headers are the heaviest parse of every test file (top-level CMakeLists.txt).
  target_precompile_headers(molsph_tests PRIVATE ${MOLSPH_PRECOMPILED_HEADERS}
    <boost/test/unit_test.hpp> <boost/test/data/test_case.hpp> <boost/test/data/monomorphic.hpp>)
  # test_main.cpp defines BOOST_TEST_MODULE before its first include, which makes unit_test.hpp
  # emit main(): a precompiled unit_test.hpp ahead of that #define would not.
  set_source_files_properties(test_main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()

foreach(src ${MOLSPH_TEST_SOURCES})
  file(STRINGS ${src} suites REGEX "^BOOST_AUTO_TEST_SUITE\\(")
  foreach(line ${suites})
    string(REGEX REPLACE "^BOOST_AUTO_TEST_SUITE\\(([A-Za-z0-9_]+).*" "\\1" suite "${line}")
    # A suite opened in two #if branches of one file (driver/ranks_test.cpp) is one test.
    if(NOT TEST ${suite})
      add_test(NAME ${suite} COMMAND molsph_tests --run_test=${suite} --log_level=message)
    endif()
  endforeach()
endforeach()

# The hostile suites (tests/hostile/): the binary run as a careless user or script would.
# Label `hostile` (ctest -L hostile); each suite is kept under ~60 s so that they run in parallel.
file(GLOB MOLSPH_HOSTILE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hostile/*_test.cpp)
foreach(src ${MOLSPH_HOSTILE_SOURCES})
  file(STRINGS ${src} suites REGEX "^BOOST_AUTO_TEST_SUITE\\(")
  foreach(line ${suites})
    string(REGEX REPLACE "^BOOST_AUTO_TEST_SUITE\\(([A-Za-z0-9_]+).*" "\\1" suite "${line}")
    set_tests_properties(${suite} PROPERTIES LABELS hostile TIMEOUT 600)
  endforeach()
endforeach()

# Long physics runs that repeat, under the sanitizers, code another sanitized suite already
# executes: ASan/UBSan find memory and UB defects per code path, not per formulation constant or
# end time, so these add minutes (193-255 s each under ASan) and no path. The release suite (the
# README's test command) runs them all. What covers each path under the sanitizers instead:
#   corrected_drop_runs_corrected, corrected_drop_runs_standard_corrected: the same driver path as
#     corrected_drop_runs_standard; the corrected pair loops by corrected_sph (both corrected
#     formulations, every pair-gradient variant), corrected_drop_readings and density_diffusion_drop.
#   density_diffusion_dam_break_standard_corrected: density_diffusion_dam_break_corrected runs the
#     same dam-break + diffusion path with the corrected formulation; standard-corrected's loops
#     (and its diffusion term, a compile-time flag of the same template) by corrected_sph and
#     density_diffusion.
#   hydrostatic_column_corrected: the hydrostatic-column scene and its probe by hydrostatic_column
#     (standard SPH); the corrected loops as above.
#   density_diffusion_dam_break_corrected (151 s under ASan): energy_rate runs the dam break with
#     every formulation at its defaults (density diffusion on for the corrected ones) through the
#     same scene, driver and diffusion code; density_diffusion tests the term itself.
#   density_diffusion_drop (44 s): the drop with the corrected formulations and their diffusion
#     by corrected_sph (the default variants) and corrected_drop_runs_standard (the driver path).
#   density_diffusion_column (part of the 200 s density_diffusion took under ASan): column runs of
#     the term the density_diffusion cases test; the dam-break scene with it by energy_rate.
#   runaway_guard_stable_runs (most of the 346 s runaway_guard took): nine stable physics runs that
#     the guard must not stop; its code runs in every sanitized driver run and in runaway_guard.
#   hydrostatic_column: the standard-SPH column runs to 2 s; the probe code by pressure_probe and
#     the probe specs by the hostile suites, the tank by dam_break.
#   hydrostatic_column_corrected_dummy_walls: the dummy walls with both corrected formulations by
#     dummy_wall (set-up and first right-hand side) and dam_break_dummy_walls (short runs).
#   dam_break_wall_viscosity: the fluid-wall viscosity by wall_artificial_viscosity (the term) and
#     dam_break_dummy_walls (the corrected formulations run it at their default wall_alpha).
#   dam_break_particle_shifting: the shifting term by particle_shifting (the term, and a column's
#     first right-hand side through the composed system), and dam_break_dummy_walls (corrected SPH
#     runs it at its default).
#   corrected_drop_runs_standard (86 s): the drop through the binary with each integrator; the
#     integrators' code by integrator_order (every table, in process), the driver by resume,
#     command_line and the hostile suites.
set_tests_properties(corrected_drop_runs_corrected corrected_drop_runs_standard_corrected
  density_diffusion_dam_break_standard_corrected density_diffusion_dam_break_corrected density_diffusion_drop
  hydrostatic_column_corrected density_diffusion_column runaway_guard_stable_runs hydrostatic_column
  hydrostatic_column_corrected_dummy_walls dam_break_wall_viscosity dam_break_particle_shifting
  corrected_drop_runs_standard PROPERTIES LABELS sanitizer_repeat)

# The longest suites start first (CTest runs a set in descending COST when it has no timings of
# its own, as in a fresh clone): otherwise one of them can be the last to start and run alone on
# one core (energy_rate, 124 s at the end of the sanitizer phase of 2026-12-17).
set_tests_properties(resume runaway_guard energy_rate dam_break_dummy_walls sigkill_leaves_whole_files
  hostile_signals_late dam_break_wall_viscosity hydrostatic_column_corrected hydrostatic_column_corrected_dummy_walls
  dam_break_particle_shifting PROPERTIES COST 100)

# Label `mpi` (ctest -L mpi): the runs on several ranks, or, without MPI, the refusal of them
# (ranks_resume has nothing to run without MPI).
set_tests_properties(ranks ranks_resume PROPERTIES LABELS mpi)
if(NOT MOLSPH_HAVE_MPI)
  set_tests_properties(ranks_resume PROPERTIES DISABLED TRUE)
endif()

# Byte-for-byte references written by the release preset's build (golden/golden_outputs_test.cpp):
# other flags (the sanitizer preset has no -march=native, hence no FMA contraction) give other
# last digits, so that preset leaves them out.
set_tests_properties(golden_outputs PROPERTIES LABELS release_bits)

# Without OpenMP (the sanitizer preset) thread_determinism has nothing to compare: its 1- and
# 2-thread runs are the same serial code. Its enable_if<kHaveOpenMP> does not stop it here, since
# Boost.Test runs a disabled suite that --run_test names explicitly, as CTest does (measured: the
# sanitizer phase spent 337 s on it). CTest disables it instead; the release suite runs it.
if(NOT MOLSPH_OPENMP)
  set_tests_properties(thread_determinism PROPERTIES DISABLED TRUE)
endif()
