# hevcal_mdf4: an ASAM MDF 4.x reader and writer (server/mdf4/mdf4_reader.h, mdf4_writer.h).
# Its own library: it links only hevcal_core (Status/Result) and zlib (DZ blocks), so the
# format code can be tested and fuzzed on its own.
add_library(hevcal_mdf4 STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/mdf4_format.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mdf4_reader.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mdf4_writer.cc)
target_include_directories(hevcal_mdf4 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hevcal_mdf4 PUBLIC hevcal_core PRIVATE ZLIB::ZLIB)
