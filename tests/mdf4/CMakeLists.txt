# The MDF4 reader and writer alone: files assembled field by field from the ASAM MDF 4.1
# block layouts (spec_bytes.h; zlib for the DZ blocks), and the writer read back.
find_package(ZLIB REQUIRED)
hevcal_add_test_suite(hevcal_mdf4_tests ${CMAKE_CURRENT_SOURCE_DIR} hevcal_mdf4 ZLIB::ZLIB)
