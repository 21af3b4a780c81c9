# hevcal_server: HTTP, storage, jobs, codecs, exports and CLI; and the `hevcal` binary.
find_package(Boost 1.81 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
# zlib (Debian zlib1g-dev) for Content-Encoding: gzip of cached downloads (server/util/gzip.h).
find_package(ZLIB REQUIRED)
# NLopt (Debian libnlopt-cxx-dev) for the calibration optimizer in server/optimize/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)

# migrations/NNNN_name.sql are compiled into the binary (see server/storage/migrator.h).
# Adding a file re-runs CMake (CONFIGURE_DEPENDS); editing one regenerates the source.
file(GLOB HEVCAL_MIGRATION_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/migrations/*.sql)
set(HEVCAL_EMBEDDED_MIGRATIONS ${PROJECT_BINARY_DIR}/generated/embedded_migrations.cc)
add_custom_command(
  OUTPUT ${HEVCAL_EMBEDDED_MIGRATIONS}
  COMMAND ${CMAKE_COMMAND} -DMIGRATIONS_DIR=${PROJECT_SOURCE_DIR}/migrations
          -DOUTPUT=${HEVCAL_EMBEDDED_MIGRATIONS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/storage/embed_migrations.cmake
  DEPENDS ${HEVCAL_MIGRATION_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/storage/embed_migrations.cmake
  COMMENT "Embedding migrations/*.sql"
  VERBATIM)

# server/mdf4 is its own library (the MDF4 reader and writer, tested and fuzzed alone).
add_subdirectory(mdf4)

file(GLOB_RECURSE HEVCAL_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER HEVCAL_SERVER_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
list(FILTER HEVCAL_SERVER_SOURCES EXCLUDE REGEX ".*/server/mdf4/.*")
add_library(hevcal_server STATIC ${HEVCAL_SERVER_SOURCES} ${HEVCAL_EMBEDDED_MIGRATIONS})
target_include_directories(hevcal_server PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# GCC 12 reports -Wrestrict false positives for `"literal" + std::string(...)` at -O2 and
# above (GCC PR 105329, fixed in GCC 13); with -Werror they would break the build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(hevcal_server PUBLIC -Wno-restrict)
endif()
target_link_libraries(hevcal_server PUBLIC hevcal_core hevcal_mdf4 Boost::headers nlohmann_json::nlohmann_json
  SQLite::SQLite3 OpenSSL::Crypto ZLIB::ZLIB Threads::Threads PkgConfig::NLOPT)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  add_executable(hevcal ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  target_link_libraries(hevcal PRIVATE hevcal_server)
  set_target_properties(hevcal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
