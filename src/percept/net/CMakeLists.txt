# The IDL messages compiled by Cyclone DDS's idlc at build time (C types and descriptors).
if(TARGET CycloneDDS::idlc)
  set(PERCEPT_IDLC CycloneDDS::idlc)
else()
  find_program(PERCEPT_IDLC idlc REQUIRED)  # Debian: cyclonedds-tools
endif()
set(idl ${CMAKE_CURRENT_SOURCE_DIR}/idl/Percept.idl)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/idl)
add_custom_command(
  OUTPUT ${gen}/Percept.c ${gen}/Percept.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND ${PERCEPT_IDLC} -x final -o ${gen} ${idl}
  DEPENDS ${idl}
  COMMENT "idlc: src/percept/net/idl/Percept.idl"
  VERBATIM)
percept_add_module(net
  SOURCES Bus.cpp ClockService.cpp ClockSync.cpp Codec.cpp Messages.cpp UdpStream.cpp ${gen}/Percept.c
  PUBLIC_DEPS percept::core
  PRIVATE_DEPS CycloneDDS::ddsc nlohmann_json::nlohmann_json)
target_include_directories(percept_net PRIVATE $<BUILD_INTERFACE:${gen}>)
# The generated C is not held to the project's warnings.
set_source_files_properties(${gen}/Percept.c PROPERTIES COMPILE_OPTIONS "-w")
