# The service layer without HTTP: storing, decoding once, caches, resolving references.
hevcal_add_test_suite(hevcal_service_tests ${CMAKE_CURRENT_SOURCE_DIR} hevcal_server)
