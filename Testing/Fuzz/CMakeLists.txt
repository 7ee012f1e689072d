# libFuzzer targets (clang; in the sanitizer tree, FOAMVTK_BUILD_FUZZERS=ON, see
# scripts/test.sh): the whole project is compiled with -fsanitize=fuzzer-no-link,address,undefined
# and each target links libFuzzer's main. ctest runs each for a fixed number of inputs from a
# fixed seed (the same run on every machine: a finding in CI is a finding here), starting from the
# seed corpus Testing/Fuzz/corpus/<kind> and keeping new inputs in a fresh folder of the build tree.
# FOAMVTK_FUZZ_SCALE multiplies the inputs (1: about a minute per target on this machine).
set(FOAMVTK_FUZZ_SCALE 1 CACHE STRING "Multiplier of the fuzz inputs per target in ctest")

foreach(target vtp:FoamFuzzPolyData:60000 pvd:FoamFuzzSeriesIndex:50000)
  string(REPLACE ":" ";" pair ${target})
  list(GET pair 0 corpus)
  list(GET pair 1 name)
  list(GET pair 2 runs)
  math(EXPR runs "${runs} * ${FOAMVTK_FUZZ_SCALE}")
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE FoamVTK::VTK FoamVTK::Core VTK::IOXML)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  vtk_module_autoinit(TARGETS ${name} MODULES VTK::IOXML VTK::CommonDataModel)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${corpus})
  add_test(NAME Fuzz.${name}
    COMMAND ${CMAKE_COMMAND} -E env
      ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/Testing/lsan.supp"
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
      $<TARGET_FILE:${name}> -runs=${runs} -seed=1 -max_total_time=1200 -timeout=20
      -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1
      -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}-
      ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 1500
    FIXTURES_REQUIRED fuzz-corpus-${corpus})
  add_test(NAME Fuzz.${name}.Corpus
    COMMAND sh -c "rm -rf '${work}' && mkdir -p '${work}'")
  set_tests_properties(Fuzz.${name}.Corpus PROPERTIES FIXTURES_SETUP fuzz-corpus-${corpus})
endforeach()
