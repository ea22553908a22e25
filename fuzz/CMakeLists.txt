# libFuzzer targets (issue 12): built only with -DDYSMAL_FUZZ=ON and clang; run by
# scripts/ci-checks.sh for a bounded time, seeded with tests/bad_inputs/cases and the examples.
foreach(target fuzz_pipeline fuzz_state fuzz_checkpoint)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE dysmal_app_support dysmal_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES ENABLE_EXPORTS ON)
endforeach()
