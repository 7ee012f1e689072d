# libFuzzer targets (clang; configure a tree of their own with FOAMVTK_BUILD_FUZZERS=ON, see
# scripts/test.sh): the whole project is compiled with -fsanitize=fuzzer-no-link,address,undefined
# and each target links libFuzzer's main. ctest runs each for FOAMVTK_FUZZ_SECONDS from the seed
# corpus (Testing/Fuzz/corpus/<target>, copied into the build tree, where new inputs are kept).
set(FOAMVTK_FUZZ_SECONDS 60 CACHE STRING "Seconds of fuzzing per target in ctest")

foreach(target vtp:FoamFuzzPolyData pvd:FoamFuzzSeriesIndex)
  string(REPLACE ":" ";" pair ${target})
  list(GET pair 0 corpus)
  list(GET pair 1 name)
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
      $<TARGET_FILE:${name}> -max_total_time=${FOAMVTK_FUZZ_SECONDS} -timeout=20
      -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1
      -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}-
      ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 600
    FIXTURES_REQUIRED fuzz-corpus-${corpus})
  add_test(NAME Fuzz.${name}.Corpus COMMAND ${CMAKE_COMMAND} -E make_directory ${work})
  set_tests_properties(Fuzz.${name}.Corpus PROPERTIES FIXTURES_SETUP fuzz-corpus-${corpus})
endforeach()
