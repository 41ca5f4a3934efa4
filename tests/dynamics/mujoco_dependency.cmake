# MuJoCo (Debian's libmujoco-dev), a test- and benchmark-only dependency: the second engine the
# dynamics are cross-checked and timed against. Optional: without it the MuJoCo tests and the
# dynamics benchmark are skipped with a message. Found by path rather than find_package(mujoco)
# because Debian's mujocoConfig.cmake names /usr/include/libqhull_r/, which is absent unless
# libqhull-dev is installed, and CMake rejects an imported target with a missing include path.
if(NOT TARGET dyson_mujoco)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(MUJOCO_LIBRARY mujoco)
  if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
    add_library(dyson_mujoco INTERFACE)
    target_include_directories(dyson_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
    target_link_libraries(dyson_mujoco INTERFACE ${MUJOCO_LIBRARY})
    message(STATUS "MuJoCo: ${MUJOCO_LIBRARY}")
  else()
    message(STATUS "MuJoCo not found (apt-get install libmujoco-dev): skipping the MuJoCo "
                   "cross-checks and the dynamics benchmark")
  endif()
endif()
