# libFuzzer targets, one per decoder (clang only; built by `make fuzz` with HELIGUARD_FUZZ=ON,
# under AddressSanitizer and UndefinedBehaviorSanitizer). Each checks properties that must
# hold for any input, and traps when one does not.
foreach(format gdl90 mavlink opensky daa)
  add_executable(fuzz_${format} fuzz_${format}.cc)
  target_link_libraries(fuzz_${format} PRIVATE heliguard::traffic)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  heliguard_warnings(fuzz_${format})
endforeach()
