# The layers of hevcal, lowest first, and what each may include besides itself (the one
# table of the layer order; server/CMakeLists.txt links the targets the same way and
# check_layers.cmake fails the build on an include against it):
#
#   core < util, mdf4 < codec < storage, testcell < export, optimize < signing < auth, config
#        < service < jobs < http < api < cli < main
#
# HEVCAL_LAYER_<name>_DIR   the files of the layer (a folder, or a file stem at server/)
# HEVCAL_LAYER_<name>_USES  the layers its files may include
set(HEVCAL_LAYERS core util mdf4 codec testcell storage export optimize signing auth config service jobs http api cli main)

set(HEVCAL_LAYER_core_DIR core)
set(HEVCAL_LAYER_core_USES "")
set(HEVCAL_LAYER_util_DIR server/util)
set(HEVCAL_LAYER_util_USES core)
set(HEVCAL_LAYER_mdf4_DIR server/mdf4)
set(HEVCAL_LAYER_mdf4_USES core)
set(HEVCAL_LAYER_codec_DIR server/codec)
set(HEVCAL_LAYER_codec_USES core util mdf4)
set(HEVCAL_LAYER_testcell_DIR server/testcell)
set(HEVCAL_LAYER_testcell_USES core util mdf4 codec)
set(HEVCAL_LAYER_storage_DIR server/storage)
set(HEVCAL_LAYER_storage_USES core util mdf4 codec)
set(HEVCAL_LAYER_export_DIR server/export)
set(HEVCAL_LAYER_export_USES core util mdf4 codec)
set(HEVCAL_LAYER_optimize_DIR server/optimize)
set(HEVCAL_LAYER_optimize_USES core util mdf4 codec)
set(HEVCAL_LAYER_signing_DIR server/signing)
set(HEVCAL_LAYER_signing_USES core util mdf4 codec export)
set(HEVCAL_LAYER_auth_DIR server/auth)
set(HEVCAL_LAYER_auth_USES core util mdf4 codec storage)
set(HEVCAL_LAYER_config_DIR server/config)
set(HEVCAL_LAYER_config_USES core util codec)
set(HEVCAL_LAYER_service_DIR server/service)
set(HEVCAL_LAYER_service_USES core util mdf4 codec testcell storage export optimize signing)
set(HEVCAL_LAYER_jobs_DIR server/jobs)
set(HEVCAL_LAYER_jobs_USES core util mdf4 codec testcell storage export optimize signing service)
set(HEVCAL_LAYER_http_DIR server/http)
set(HEVCAL_LAYER_http_USES core util mdf4 codec auth)
set(HEVCAL_LAYER_api_DIR server/api)
set(HEVCAL_LAYER_api_USES core util mdf4 codec testcell storage export optimize signing auth config service jobs http)
set(HEVCAL_LAYER_cli_DIR server/cli)
set(HEVCAL_LAYER_cli_USES core util mdf4 codec testcell storage export optimize signing auth config service jobs http api)
set(HEVCAL_LAYER_main_DIR server/main)
set(HEVCAL_LAYER_main_USES core util cli)
