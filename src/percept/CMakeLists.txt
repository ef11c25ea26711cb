# The library's modules, in dependency order; `percept info` lists them from here.
set(PERCEPT_MODULES core io cloud sim track detect calib fall fusion nn pose reid pipeline net view train eval)
string(REPLACE ";" ", " PERCEPT_MODULES_STR "${PERCEPT_MODULES}")
foreach(module IN LISTS PERCEPT_MODULES)
  add_subdirectory(${module})
endforeach()
