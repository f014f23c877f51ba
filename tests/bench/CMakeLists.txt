if(NOT TARGET graspmap_bench)
  return()
endif()
graspmap_add_test(test_bench SOURCES test_table1.cpp test_configurability.cpp test_sampler_benchmark.cpp test_pooled_placements.cpp LIBS graspmap::bench graspmap_io
  E2E "Table1.SmallRun*:Configurability.*")
