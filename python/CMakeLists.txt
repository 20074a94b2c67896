# The Python package `reemvs` (python/reemvs, its native part _reemvs from
# python/src/module.cpp): built into <build>/python/reemvs, importable from
# there (PYTHONPATH=<build>/python) and installed into Debian's Python path.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, with numpy (python3 on PATH may be another)
find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(REEMVS_PYTHON_DIR "${CMAKE_BINARY_DIR}/python/reemvs")
pybind11_add_module(_reemvs MODULE src/module.cpp)
target_link_libraries(_reemvs PRIVATE reemvs_app)
target_compile_options(_reemvs PRIVATE ${REEMVS_WARNINGS})
set_target_properties(_reemvs PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${REEMVS_PYTHON_DIR}")

file(GLOB REEMVS_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/reemvs/*.py")
set(REEMVS_PYTHON_COPIES "")
foreach(f IN LISTS REEMVS_PYTHON_SOURCES)
  get_filename_component(name "${f}" NAME)
  add_custom_command(OUTPUT "${REEMVS_PYTHON_DIR}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy "${f}" "${REEMVS_PYTHON_DIR}/${name}" DEPENDS "${f}")
  list(APPEND REEMVS_PYTHON_COPIES "${REEMVS_PYTHON_DIR}/${name}")
endforeach()
add_custom_target(reemvs_python ALL DEPENDS ${REEMVS_PYTHON_COPIES} _reemvs)

# Debian's path for packages of the system's python3 (the .deb ships it there too).
set(REEMVS_PYTHON_INSTALL_DIR "lib/python3/dist-packages/reemvs")
install(TARGETS _reemvs LIBRARY DESTINATION "${REEMVS_PYTHON_INSTALL_DIR}")
install(FILES ${REEMVS_PYTHON_SOURCES} DESTINATION "${REEMVS_PYTHON_INSTALL_DIR}")
