# Google Benchmark programs: every *_bench.cpp here is one program, bench_<name>.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_srcs})
  get_filename_component(bname ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" bname ${bname})
  add_executable(bench_${bname} ${src})
  target_link_libraries(bench_${bname} PRIVATE mpspd_app_lib benchmark::benchmark)
  set_target_properties(bench_${bname} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
