# The job queue without HTTP: its state machine, cancel, shutdown and recovery, with a fake
# clock and test runners; and the typed requests of the real job types.
hevcal_add_test_suite(hevcal_jobs_tests ${CMAKE_CURRENT_SOURCE_DIR} hevcal_server)
