# Installable CMake package: find_package(percept) then link percept::core, percept::io, ...
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(percept_modules GLOBAL PROPERTY PERCEPT_MODULES)
install(TARGETS ${percept_modules} EXPORT perceptTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/percept DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "internal" EXCLUDE)
install(DIRECTORY ${PROJECT_BINARY_DIR}/generated/percept DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS percept RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/percept)
# The viewer's page, and the two three.js files it uses (web/node_modules, scripts/fetch-web.sh).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/percept/web
        PATTERN "tests" EXCLUDE PATTERN "node_modules" EXCLUDE PATTERN "package*.json" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.module.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/percept/web/node_modules/three/build OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/web/node_modules/three/examples/jsm/controls/OrbitControls.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/percept/web/node_modules/three/examples/jsm/controls OPTIONAL)
# percept's own trained models (the person classifiers), found like the fetched ones.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/percept DESTINATION ${CMAKE_INSTALL_DATADIR}/percept/models)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/percept)
install(EXPORT perceptTargets NAMESPACE percept:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/perceptConfig.cmake.in
  ${PROJECT_BINARY_DIR}/perceptConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/perceptConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/perceptConfig.cmake
              ${PROJECT_BINARY_DIR}/perceptConfigVersion.cmake DESTINATION ${config_dir})
