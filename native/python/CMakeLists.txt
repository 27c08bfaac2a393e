find_package(pybind11 CONFIG REQUIRED)

file(GLOB WALKTUNE_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_native MODULE ${WALKTUNE_BINDING_SOURCES})
target_link_libraries(_native PRIVATE walktune_core)

# The module is recorded with the Python version it was built for; the package's loader compares it
# with the running interpreter before importing the module so a mismatch gets a readable message.
set(WALKTUNE_PACKAGE_DIR ${PROJECT_SOURCE_DIR}/addon/walktune)
execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import sys; print('%d.%d.%d' % sys.version_info[:3])"
                OUTPUT_VARIABLE WALKTUNE_MODULE_PYTHON OUTPUT_STRIP_TRAILING_WHITESPACE)
target_compile_definitions(_native PRIVATE WALKTUNE_MODULE_PYTHON="${WALKTUNE_MODULE_PYTHON}"
                                           WALKTUNE_VERSION="${PROJECT_VERSION}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/build_info.py.in ${WALKTUNE_PACKAGE_DIR}/_build_info.py @ONLY)
set_target_properties(_native PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${WALKTUNE_PACKAGE_DIR}
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${WALKTUNE_PACKAGE_DIR}
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${WALKTUNE_PACKAGE_DIR})
message(STATUS "walktune: module walktune._native for Python ${WALKTUNE_MODULE_PYTHON} -> ${WALKTUNE_PACKAGE_DIR}")
