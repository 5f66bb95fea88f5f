find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per part; each folder's *_test.cpp files join it.
function(mpspd_test_suite name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(srcs)
    add_executable(${name} ${srcs})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      MPSPD_SOURCE_DIR="${CMAKE_SOURCE_DIR}" MPSPD_BINARY_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${dir})
  endif()
endfunction()

mpspd_test_suite(core_tests core mpspd_core)
mpspd_test_suite(io_tests io mpspd_io mpspd_geometry)
mpspd_test_suite(geometry_tests geometry mpspd_geometry)
mpspd_test_suite(contact_tests contact mpspd_contact)
mpspd_test_suite(mps_tests mps mpspd_mps)
mpspd_test_suite(pd_tests pd mpspd_pd)
mpspd_test_suite(coupling_tests coupling mpspd_coupling)
mpspd_test_suite(app_tests app mpspd_app_lib)

# Whole-program tests (run the built mpspd on cases) are scripts in tests/cli/.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${cli_tests})
  get_filename_component(tname ${t} NAME_WE)
  add_test(NAME cli.${tname} COMMAND bash ${t} $<TARGET_FILE:mpspd> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.${tname} PROPERTIES LABELS cli TIMEOUT 600)
endforeach()
file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/py/test_*.py)
foreach(t ${py_tests})
  get_filename_component(tname ${t} NAME_WE)
  add_test(NAME py.${tname} COMMAND /usr/bin/python3 ${t} $<TARGET_FILE:mpspd> ${CMAKE_SOURCE_DIR})
  set_tests_properties(py.${tname} PROPERTIES LABELS py TIMEOUT 900)
endforeach()

# Helper for tests/py/test_vtu_roundtrip.py: writes a VTU series with known fields
# (the Python test finds it as <folder of mpspd>/tests/vtu_sample_writer).
add_executable(vtu_sample_writer io/vtu_sample_writer.cpp)
target_link_libraries(vtu_sample_writer PRIVATE mpspd_io)
set_target_properties(vtu_sample_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
