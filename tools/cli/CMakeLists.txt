# The command-line layer of every program under tools/: option values CLI11 cannot check
# by itself, and one entry that turns errors into the README's exit statuses.
wt_library(wt_cli option_values.cpp tool_main.cpp)
target_link_libraries(wt_cli PUBLIC CLI11::CLI11 PRIVATE wt_budgets)
