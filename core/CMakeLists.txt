# The engine: no Qt here. The target sees only Eigen, NLopt, Box2D, SUNDIALS (with KLU and CAMD) and
# nlohmann/json.
file(GLOB RHEO_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rheoshape_core STATIC ${RHEO_CORE_SOURCES})
target_include_directories(rheoshape_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rheoshape_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt_cxx box2d::box2d
          SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared SUNDIALS::KLU
          ${RHEOSHAPE_CAMD_LIBRARY} Threads::Threads)
rheoshape_warnings(rheoshape_core)
# Eigen's and the standard library's headers, parsed once instead of in each of the 19 files (1.5 s each;
# tests/CMakeLists.txt says how to build without).
target_precompile_headers(rheoshape_core PRIVATE
  <Eigen/Core> <Eigen/SparseCore> <algorithm> <cmath> <functional> <memory> <string> <vector>)
