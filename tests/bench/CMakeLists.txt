if(NOT TARGET graspmap_bench)
  return()
endif()
graspmap_add_test(test_bench SOURCES test_table1.cpp LIBS graspmap::bench)
