add_subdirectory(sapf)
add_subdirectory(maps)
