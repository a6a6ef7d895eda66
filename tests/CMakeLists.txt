# One QtTest executable per source file: tests/core/tst_<module>.cpp tests a core module,
set(CMAKE_AUTOMOC ON)
# tests/ui/tst_<thing>.cpp drives real widgets offscreen, tests/cli/tst_<thing>.cpp runs the executables.
set(RHEO_TEST_ENV
  QT_QPA_PLATFORM=offscreen
  RHEOSHAPE_SOURCE_DIR=${CMAKE_SOURCE_DIR}
  RHEOSHAPE_CLI=$<TARGET_FILE:rheoshape-cli>)
if(RHEOSHAPE_GUI)
  list(APPEND RHEO_TEST_ENV RHEOSHAPE_GUI=$<TARGET_FILE:rheoshape>)
endif()

# The flags every test compiles with; a precompiled header is reused only by targets with the same ones.
function(rheoshape_test_flags target libs)
  target_link_libraries(${target} PRIVATE ${libs} Qt6::Test)
  target_compile_definitions(${target} PRIVATE RHEOSHAPE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  rheoshape_warnings(${target})
endfunction()

# Precompiled headers, one per kind of test (core, ui), built once by an object library and reused by every
# test of that kind: parsing <QtTest> (and Qt Widgets) took 3-5 s of each test's 6-16 s compile, over 28
# tests and two CI builds. Only third-party headers go in, so editing core/ does not rebuild them.
# -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON builds without them, which shows a missing include.
# The anchor's own source is empty: it exists to build the header.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pch_anchor.cpp CONTENT "// builds the tests' precompiled header\n")
function(rheoshape_test_pch anchor libs)
  add_library(${anchor} OBJECT ${CMAKE_CURRENT_BINARY_DIR}/pch_anchor.cpp)
  set_target_properties(${anchor} PROPERTIES AUTOMOC OFF)
  rheoshape_test_flags(${anchor} "${libs}")
  target_precompile_headers(${anchor} PRIVATE ${ARGN})
endfunction()
set(RHEO_TEST_PCH_HEADERS <QtTest> <Eigen/Core> <cmath> <functional> <memory> <string> <vector>)
rheoshape_test_pch(rheoshape_test_pch_core rheoshape_core ${RHEO_TEST_PCH_HEADERS})
if(RHEOSHAPE_GUI)
  rheoshape_test_pch(rheoshape_test_pch_ui rheoshape_ui ${RHEO_TEST_PCH_HEADERS}
    <QApplication> <QComboBox> <QDir> <QLabel> <QPushButton> <QSlider> <QTemporaryDir> <QWidget>)
endif()

function(rheoshape_add_test file libs pch)
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file})
  rheoshape_test_flags(${name} "${libs}")
  target_precompile_headers(${name} REUSE_FROM ${pch})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${RHEO_TEST_ENV}" TIMEOUT 900)
endfunction()

file(GLOB core_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/tst_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/tst_*.cpp)
foreach(t ${core_tests})
  rheoshape_add_test(${t} rheoshape_core rheoshape_test_pch_core)
endforeach()
target_link_libraries(tst_vector_kernels PRIVATE SUNDIALS::nvecserial_shared)  # compares with the original
if(RHEOSHAPE_GUI)
  file(GLOB ui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/tst_*.cpp)
  foreach(t ${ui_tests})
    rheoshape_add_test(${t} rheoshape_ui rheoshape_test_pch_ui)
  endforeach()
endif()
