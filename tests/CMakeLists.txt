find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)

# One runner holds every suite (one Boost.Test main keeps the build short on two cores); CTest
# registers each suite as its own test so failures are reported per suite.
file(GLOB_RECURSE MOLSPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(molsph_tests test_main.cpp ${MOLSPH_TEST_SOURCES})
target_link_libraries(molsph_tests PRIVATE molsph_core molsph_warnings Boost::unit_test_framework)
target_compile_definitions(molsph_tests PRIVATE BOOST_TEST_DYN_LINK
  MOLSPH_BINARY="$<TARGET_FILE:molsph>" MOLSPH_PYTHON="${MOLSPH_PYTHON}")
add_dependencies(molsph_tests molsph)

foreach(src ${MOLSPH_TEST_SOURCES})
  file(STRINGS ${src} suites REGEX "^BOOST_AUTO_TEST_SUITE\\(")
  foreach(line ${suites})
    string(REGEX REPLACE "^BOOST_AUTO_TEST_SUITE\\(([A-Za-z0-9_]+).*" "\\1" suite "${line}")
    add_test(NAME ${suite} COMMAND molsph_tests --run_test=${suite} --log_level=message)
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
