# _srm: the pybind11 module (thin bindings); the Pythonic package `srm` (python/srm) sits on top of it.
# Debian's interpreter: configure with -DPython_EXECUTABLE=/usr/bin/python3 (scripts/build.sh does).
find_package(Python COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_srm
    src/module.cpp
    src/core.cpp
    src/evaluation.cpp
    src/semantic.cpp
    src/exploration.cpp
    src/strategies.cpp
    src/reference_tour.cpp
    src/planning.cpp
)
target_link_libraries(_srm PRIVATE srm_evaluation srm_planners)
# pybind11's and Python's include directories come from imported targets, hence SYSTEM: our warnings apply to our
# sources only.
srm_set_warnings(_srm)
# PYTHONPATH=<build>/python finds the module.
set_target_properties(_srm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
