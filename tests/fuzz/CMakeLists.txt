# Fuzz targets for the readers of user input (docs/RELIABILITY.md). In every build each
# target's entry point runs over its seed corpus and the inputs fuzzing once found
# (regressions/), as a ctest test. With -DWENN_FUZZ=ON (clang only) each also becomes a
# libFuzzer binary, fuzz_<name>, for tools/ci/sanitize.sh.
set(fuzz_libs_scenario wenn_scenario wenn_engine)
set(fuzz_libs_map wenn_maps wenn_engine)
set(fuzz_libs_run_file wenn_runfile)
foreach(name scenario map run_file)
  add_executable(replay_fuzz_${name} fuzz_${name}.cpp replay_inputs.cpp)
  target_link_libraries(replay_fuzz_${name} PRIVATE ${fuzz_libs_${name}} wenn_warnings)
  add_test(NAME fuzz_regressions_${name}
           COMMAND replay_fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(WENN_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs_${name}} wenn_warnings)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
