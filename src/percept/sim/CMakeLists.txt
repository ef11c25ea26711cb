percept_add_module(sim
  SOURCES
    Body.cpp
    Motion.cpp
    Renderer.cpp
    Scene.cpp
    ScenarioYaml.cpp
    Sensor.cpp
    Shapes.cpp
    Simulator.cpp
  PUBLIC_DEPS percept::io percept::core
  PRIVATE_DEPS yaml-cpp Threads::Threads)
