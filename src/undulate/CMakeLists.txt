add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(mechanics)
add_subdirectory(cli)
