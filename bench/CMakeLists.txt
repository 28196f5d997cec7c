# Benchmark programs on the C API (make bench runs them through run.sh on
# files made by c3dtool synth).  Built with the rest, never run by ctest.
find_package(Threads REQUIRED)
foreach(b bench_decode bench_params bench_stream bench_subset bench_write bench_floor
          vs_ezc3d_sum)
  add_executable(${b} ${b}.c)
  target_compile_options(${b} PRIVATE ${C3D_WARNINGS})
  target_link_libraries(${b} PRIVATE c3d_static m Threads::Threads)
  set_target_properties(${b} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
