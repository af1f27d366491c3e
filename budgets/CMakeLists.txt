find_path(CONCURRENTQUEUE_INCLUDE_DIR blockingconcurrentqueue.h PATH_SUFFIXES concurrentqueue REQUIRED)
wt_library(wt_budgets memory_account.cpp byte_size.cpp memory_plan.cpp frame_pool.cpp
  allocator_policy.cpp)
target_include_directories(wt_budgets PUBLIC ${CONCURRENTQUEUE_INCLUDE_DIR})
target_link_libraries(wt_budgets PUBLIC wt_util)
