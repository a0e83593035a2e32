# The whole-process floor of `wenn simulate` (bench/README.md, "The whole process"):
# links nothing of wenn, on purpose.
find_package(Threads REQUIRED)
add_executable(wenn_floor floor.cpp)
target_link_libraries(wenn_floor PRIVATE wenn_warnings Threads::Threads)
