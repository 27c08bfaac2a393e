# Finds the Python that Blender embeds, because the module must be built for exactly that Python:
# a module built for another minor version does not load, and Blender does not say why.
if(NOT WALKTUNE_PYTHON)
  find_program(WALKTUNE_BLENDER blender)
  if(WALKTUNE_BLENDER)
    execute_process(
      COMMAND ${WALKTUNE_BLENDER} -b --factory-startup --python-expr
              "import sys; print('WALKTUNE_PY=%d.%d' % sys.version_info[:2])"
      OUTPUT_VARIABLE _wt_blender_out ERROR_QUIET TIMEOUT 120)
    string(REGEX MATCH "WALKTUNE_PY=([0-9]+\\.[0-9]+)" _wt_match "${_wt_blender_out}")
    if(_wt_match)
      set(WALKTUNE_BLENDER_PYTHON_VERSION ${CMAKE_MATCH_1})
      message(STATUS "walktune: Blender (${WALKTUNE_BLENDER}) embeds Python ${WALKTUNE_BLENDER_PYTHON_VERSION}")
      find_program(_wt_blender_python NAMES python${WALKTUNE_BLENDER_PYTHON_VERSION}
                   PATHS /usr/bin /usr/local/bin NO_DEFAULT_PATH)
      if(_wt_blender_python)
        set(WALKTUNE_PYTHON ${_wt_blender_python})
      endif()
    endif()
  endif()
  if(NOT WALKTUNE_PYTHON)
    find_program(_wt_system_python NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
    set(WALKTUNE_PYTHON ${_wt_system_python})
    message(STATUS "walktune: Blender not found or silent; building for ${WALKTUNE_PYTHON}")
  endif()
endif()
set(PYTHON_EXECUTABLE ${WALKTUNE_PYTHON} CACHE FILEPATH "" FORCE)
set(Python_EXECUTABLE ${WALKTUNE_PYTHON} CACHE FILEPATH "" FORCE)
message(STATUS "walktune: WALKTUNE_PYTHON=${WALKTUNE_PYTHON}")
