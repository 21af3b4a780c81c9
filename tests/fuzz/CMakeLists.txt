# Fuzz targets: one LLVMFuzzerTestOneInput per *_fuzz.cc, for every parser of outside input
# (README "Developing: fuzzing"). Each corpus/<name>/ folder is its seed corpus, with the
# regression inputs of past findings.
#  - Every build: hevcal_<name>_fuzz_replay runs the target over its corpus with a plain
#    main (replay_main.cc), as the ctest test fuzz.<name>.corpus; no libFuzzer needed.
#  - -DHEVCAL_FUZZ=ON with clang (deploy/fuzz.sh): also the libFuzzer binaries
#    hevcal_<name>_fuzz, the whole build instrumented (-fsanitize=fuzzer-no-link,address,undefined).
add_library(hevcal_fuzz_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_database.cc)
target_link_libraries(hevcal_fuzz_support PUBLIC hevcal_server)
target_include_directories(hevcal_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})

file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(source IN LISTS fuzz_sources)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${stem})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  add_executable(hevcal_${stem}_replay ${source} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cc)
  target_link_libraries(hevcal_${stem}_replay PRIVATE hevcal_fuzz_support)
  add_test(NAME fuzz.${name}.corpus COMMAND hevcal_${stem}_replay ${corpus})
  set_tests_properties(fuzz.${name}.corpus PROPERTIES TIMEOUT 300 LABELS fuzz)
  if(HEVCAL_FUZZ)
    add_executable(hevcal_${stem} ${source})
    target_link_libraries(hevcal_${stem} PRIVATE hevcal_fuzz_support)
    target_link_options(hevcal_${stem} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
