# libFuzzer targets (issue 5): fuzz_scenario, fuzz_mesh and fuzz_shape feed arbitrary bytes to the
# scenario loader, the mesh importer and the shape builder under AddressSanitizer and UBSan. Build them in
# a build folder of their own (fuzz/run.sh does):
#   cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DRHEOSHAPE_FUZZ=ON \
#         -DRHEOSHAPE_GUI=OFF -DRHEOSHAPE_TESTS=OFF -DRHEOSHAPE_BENCH=OFF
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RHEOSHAPE_FUZZ needs clang++ (libFuzzer); this build uses ${CMAKE_CXX_COMPILER_ID}. "
                      "Configure a separate build folder with -DCMAKE_CXX_COMPILER=clang++.")
endif()

# The engine's sources, compiled again with coverage instrumentation and the sanitizers: libFuzzer
# steers by the coverage of the code under test, and a sanitizer catches what does not crash by itself.
# Sources, include folders and libraries are read from rheoshape_core, so this follows core/CMakeLists.txt.
get_target_property(rheo_core_dir rheoshape_core SOURCE_DIR)
get_target_property(rheo_core_sources rheoshape_core SOURCES)
get_target_property(rheo_core_includes rheoshape_core INCLUDE_DIRECTORIES)
get_target_property(rheo_core_libs rheoshape_core LINK_LIBRARIES)
set(rheo_fuzz_core_sources)
foreach(src IN LISTS rheo_core_sources)
  cmake_path(ABSOLUTE_PATH src BASE_DIRECTORY ${rheo_core_dir})
  list(APPEND rheo_fuzz_core_sources ${src})
endforeach()

set(RHEO_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(rheoshape_core_fuzz STATIC ${rheo_fuzz_core_sources})
target_include_directories(rheoshape_core_fuzz PUBLIC ${rheo_core_includes})
target_link_libraries(rheoshape_core_fuzz PUBLIC ${rheo_core_libs})
target_compile_options(rheoshape_core_fuzz PRIVATE -fsanitize=fuzzer-no-link PUBLIC ${RHEO_SANITIZERS})
rheoshape_warnings(rheoshape_core_fuzz)

foreach(target fuzz_scenario fuzz_mesh fuzz_shape)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rheoshape_core_fuzz)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${RHEO_SANITIZERS})
  rheoshape_warnings(${target})
endforeach()

# Turns the bundled scenarios into seeds for fuzz_mesh and fuzz_shape (run.sh calls it). A plain
# program, but on the instrumented engine (the sanitizer runtime has the coverage hooks), so that the
# engine is compiled once here, not twice.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE rheoshape_core_fuzz)
target_link_options(make_seeds PRIVATE ${RHEO_SANITIZERS})
rheoshape_warnings(make_seeds)
