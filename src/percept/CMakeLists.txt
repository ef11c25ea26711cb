# One static library per module, in dependency order (ARCHITECTURE.md).
add_subdirectory(core)
add_subdirectory(io)
