# The web viewer (docs/viewer.md): plain ES modules in src/, bundled by esbuild into
# <build>/viewer/dist/{index.html,viewer.js,viewer.css}, which `dyson view` serves and inlines and
# `dyson movie` renders. Its npm packages come from the committed package-lock.json (`npm ci`,
# run by scripts/setup.sh); nothing is fetched when the viewer runs.
find_program(DYSON_NODE node REQUIRED)
file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
set(viewer_dist ${CMAKE_CURRENT_BINARY_DIR}/dist)
add_custom_command(
  OUTPUT ${viewer_dist}/index.html ${viewer_dist}/viewer.js ${viewer_dist}/viewer.css
  COMMAND ${DYSON_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs --out ${viewer_dist}
  DEPENDS ${viewer_sources} ${CMAKE_CURRENT_SOURCE_DIR}/index.html
          ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Bundling the viewer (esbuild)"
  VERBATIM)
add_custom_target(dyson_viewer ALL
  DEPENDS ${viewer_dist}/index.html ${viewer_dist}/viewer.js ${viewer_dist}/viewer.css)
set(DYSON_VIEWER_BUILD_DIR ${viewer_dist} PARENT_SCOPE)
