# The server: one static library per layer (cmake/layers.cmake), linked downhill, and the
# `hevcal` binary. Source lists are explicit: a new file goes into its layer's list below.
# Every layer depends on hevcal_layer_check, which fails the build when a file includes a
# layer above its own.
find_package(Boost 1.81 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
# zlib (Debian zlib1g-dev) for Content-Encoding: gzip of cached downloads (server/util/gzip.h).
find_package(ZLIB REQUIRED)
# NLopt (Debian libnlopt-cxx-dev) for the calibration optimizer in server/optimize/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)

# The include check (cmake/check_layers.cmake) runs whenever a source or header changes.
file(GLOB_RECURSE HEVCAL_CHECKED_FILES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/core/*.h ${PROJECT_SOURCE_DIR}/core/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
set(HEVCAL_LAYER_STAMP ${PROJECT_BINARY_DIR}/generated/layer_check.stamp)
add_custom_command(
  OUTPUT ${HEVCAL_LAYER_STAMP}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DSTAMP=${HEVCAL_LAYER_STAMP}
          -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  DEPENDS ${HEVCAL_CHECKED_FILES} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
          ${PROJECT_SOURCE_DIR}/cmake/layers.cmake
  COMMENT "Checking the layers' includes"
  VERBATIM)
add_custom_target(hevcal_layer_check DEPENDS ${HEVCAL_LAYER_STAMP})
add_dependencies(hevcal_core hevcal_layer_check)

# hevcal_layer(NAME SOURCES a.cc ... LINKS target ...): the library hevcal_NAME.
function(hevcal_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LINKS")
  list(TRANSFORM arg_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  add_library(hevcal_${name} STATIC ${arg_SOURCES})
  target_include_directories(hevcal_${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  target_link_libraries(hevcal_${name} PUBLIC ${arg_LINKS})
  add_dependencies(hevcal_${name} hevcal_layer_check)
  # GCC 12 reports -Wrestrict false positives for `"literal" + std::string(...)` at -O2 and
  # above (GCC PR 105329, fixed in GCC 13); with -Werror they would break the build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(hevcal_${name} PUBLIC -Wno-restrict)
  endif()
endfunction()

hevcal_layer(util SOURCES
  util/clock.cc util/gzip.cc util/log.cc util/random.cc util/etag.cc util/sha256.cc util/time.cc util/utf8.cc
  LINKS hevcal_core OpenSSL::Crypto ZLIB::ZLIB Threads::Threads)

# server/mdf4: the ASAM MDF 4.x reader and writer, below codec; it links only hevcal_core
# (Status/Result) and zlib (DZ blocks), so the format code is tested and fuzzed alone.
hevcal_layer(mdf4 SOURCES
  mdf4/mdf4_format.cc mdf4/mdf4_reader.cc mdf4/mdf4_writer.cc
  LINKS hevcal_core ZLIB::ZLIB)

hevcal_layer(codec SOURCES
  codec/calibration_json.cc codec/csv.cc codec/cycle_text.cc codec/delimited_text.cc codec/dp_json.cc
  codec/json_parse.cc codec/json_reader.cc codec/label_profile.cc codec/label_profile_json.cc codec/map_form.cc
  codec/model_json.cc codec/problem_json.cc codec/reference_json.cc codec/run_json.cc codec/schedule_json.cc
  codec/schedule_edit_json.cc codec/schemas.cc codec/timeseries_mdf4.cc codec/unit_text.cc codec/validation_json.cc
  LINKS hevcal_util hevcal_mdf4 nlohmann_json::nlohmann_json)

# server/testcell: measured test-cell runs (CSV/TSV and MDF4 files, their meta) against
# their simulation.
hevcal_layer(testcell SOURCES
  testcell/measured_file.cc testcell/testrun.cc testcell/testrun_meta.cc
  LINKS hevcal_codec)

# migrations/NNNN_name.sql are compiled into the binary (see server/storage/migrator.h);
# they are data, globbed: adding a file re-runs CMake (CONFIGURE_DEPENDS), editing one
# regenerates the source.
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
hevcal_layer(storage SOURCES
  storage/calibration_repository.cc storage/database.cc storage/instance_lock.cc storage/job_repository.cc
  storage/migrator.cc storage/repositories.cc storage/run_repository.cc storage/token_repository.cc
  storage/validation_repository.cc storage/versioned_repository.cc
  LINKS hevcal_codec SQLite::SQLite3)
target_sources(hevcal_storage PRIVATE ${HEVCAL_EMBEDDED_MIGRATIONS})

hevcal_layer(export SOURCES
  export/a2l_writer.cc export/c_header_writer.cc export/calibration_export.cc export/cdfx_writer.cc
  export/csv_sections_writer.cc export/csv_writer.cc export/dcm_writer.cc export/ecu_model.cc
  export/export_input.cc export/export_tables.cc export/matlab_writer.cc
  export/svg_canvas.cc export/svg_operating_points.cc export/svg_schedule_plots.cc export/svg_traces.cc
  LINKS hevcal_codec)

hevcal_layer(optimize SOURCES
  optimize/calibrate_json.cc optimize/calibration_optimizer.cc optimize/local_search.cc optimize/optimize_json.cc
  optimize/search_parameters.cc optimize/strategy_calibration.cc
  LINKS hevcal_codec PkgConfig::NLOPT)

# Ed25519 release manifests (OpenSSL EVP) and the key store beside the database.
hevcal_layer(signing SOURCES
  signing/ed25519.cc signing/key_store.cc signing/release_manifest.cc signing/release_signer.cc
  LINKS hevcal_export OpenSSL::Crypto)

hevcal_layer(auth SOURCES
  auth/authenticator.cc auth/roles.cc
  LINKS hevcal_storage)

hevcal_layer(config SOURCES
  config.cc
  LINKS hevcal_codec)

hevcal_layer(service SOURCES
  service/catalog.cc service/content_cache.cc service/export_cache.cc service/releases.cc
  LINKS hevcal_storage hevcal_export hevcal_optimize hevcal_signing hevcal_testcell)

hevcal_layer(jobs SOURCES
  jobs/calibrate_job.cc jobs/compare_job.cc jobs/dp_job.cc jobs/generate_job.cc jobs/job_fields.cc jobs/job_queue.cc
  jobs/optimize_job.cc
  jobs/simulate_job.cc jobs/sweep_job.cc jobs/testrun_job.cc jobs/validate_job.cc
  LINKS hevcal_service)

hevcal_layer(http SOURCES
  http/message.cc http/metrics.cc http/multipart.cc http/problem.cc http/router.cc http/server.cc
  http/static_files.cc
  LINKS hevcal_auth Boost::headers)

hevcal_layer(api SOURCES
  api/calibration_diff.cc api/calibration_routes.cc api/cycle_routes.cc api/job_routes.cc api/map_routes.cc
  api/openapi.cc api/profile_routes.cc api/route_util.cc api/routes.cc api/run_routes.cc api/signing_routes.cc api/system_routes.cc api/testrun_routes.cc api/token_routes.cc
  api/vehicle_routes.cc api/versioned_routes.cc
  LINKS hevcal_http hevcal_jobs hevcal_config)

hevcal_layer(cli SOURCES
  cli/args.cc cli/calibrate_command.cc cli/commands.cc cli/compare_command.cc cli/dp_command.cc
  cli/export_command.cc cli/generate_command.cc cli/import.cc cli/migrate.cc cli/optimize_command.cc
  cli/run_inputs.cc cli/seed.cc cli/seed_modal_cycles.cc cli/seed_synthetic_demo.cc cli/serve.cc
  cli/simulate_command.cc cli/synthetic_vehicle_command.cc cli/testrun_command.cc cli/token.cc cli/verify_command.cc
  LINKS hevcal_api)

# Everything below main, for the tests and benchmarks (target_link_libraries(X hevcal_server)).
add_library(hevcal_server INTERFACE)
target_link_libraries(hevcal_server INTERFACE hevcal_cli)

add_executable(hevcal ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
target_link_libraries(hevcal PRIVATE hevcal_cli)
add_dependencies(hevcal hevcal_layer_check)
set_target_properties(hevcal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
