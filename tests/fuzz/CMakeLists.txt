# libFuzzer targets for the parsers of untrusted input (scripts/fuzz.sh builds them with clang, AddressSanitizer
# and UndefinedBehaviorSanitizer; SPIN_FUZZ instruments the whole build for coverage).
foreach(name tangent_file obj ply stl off gltf rho_file image ordering_cache)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE spin::core)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
if(SPIN_BUILD_GUI)
  foreach(name session script)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE spin_editor spin_headless)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
