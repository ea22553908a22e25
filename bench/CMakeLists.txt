add_executable(dysmal-bench bench.cc)
target_link_libraries(dysmal-bench PRIVATE dysmal_core)
set_target_properties(dysmal-bench PROPERTIES ENABLE_EXPORTS ON)
