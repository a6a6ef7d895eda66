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

function(rheoshape_add_test file libs)
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file})
  target_link_libraries(${name} PRIVATE ${libs} Qt6::Test)
  target_compile_definitions(${name} PRIVATE RHEOSHAPE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  rheoshape_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${RHEO_TEST_ENV}" TIMEOUT 900)
endfunction()

file(GLOB core_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/tst_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/tst_*.cpp)
foreach(t ${core_tests})
  rheoshape_add_test(${t} "rheoshape_core")
endforeach()
target_link_libraries(tst_vector_kernels PRIVATE SUNDIALS::nvecserial_shared)  # compares with the original
if(RHEOSHAPE_GUI)
  file(GLOB ui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/tst_*.cpp)
  foreach(t ${ui_tests})
    rheoshape_add_test(${t} "rheoshape_ui")
  endforeach()
endif()
