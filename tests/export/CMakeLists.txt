# Export tests: file formats (DCM checker, CDFX via pugixml, the A2L reader, the .h/.c through the C and C++ compilers,
# the .m through GNU Octave), SVG plots, and `hevcal export`. The checkers are a library
# (export_checks.h) so that the API tests check the HTTP downloads with the same code.
find_package(pugixml REQUIRED)
add_library(hevcal_export_checks STATIC ${CMAKE_CURRENT_SOURCE_DIR}/export_checks.cc ${CMAKE_CURRENT_SOURCE_DIR}/a2l_reader.cc)
target_link_libraries(hevcal_export_checks PUBLIC hevcal_server pugixml::pugixml GTest::gtest)
target_include_directories(hevcal_export_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hevcal_export_checks PRIVATE
  HEVCAL_SHARED_DIR="${HEVCAL_SHARED_DIR}"
  HEVCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
hevcal_add_test_suite(hevcal_export_tests ${CMAKE_CURRENT_SOURCE_DIR} hevcal_export_checks hevcal_server pugixml::pugixml)
