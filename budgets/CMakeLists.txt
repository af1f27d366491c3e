wt_library(wt_budgets memory_account.cpp)
