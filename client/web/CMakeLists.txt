# The browser client, served by warpvisd at /. Plain files, no build step: they are embedded
# into warpvis_web so the daemon serves them from any folder.
set(WARPVIS_WEB_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/style.css
  ${CMAKE_CURRENT_SOURCE_DIR}/app.js
  ${CMAKE_CURRENT_SOURCE_DIR}/camera.js
  ${CMAKE_CURRENT_SOURCE_DIR}/colormaps.js
  ${CMAKE_CURRENT_SOURCE_DIR}/connection.js
  ${CMAKE_CURRENT_SOURCE_DIR}/display.js
  ${CMAKE_CURRENT_SOURCE_DIR}/interaction.js
  ${CMAKE_CURRENT_SOURCE_DIR}/keyboard.js
  ${CMAKE_CURRENT_SOURCE_DIR}/orientation.js
  ${CMAKE_CURRENT_SOURCE_DIR}/playquality.js
  ${CMAKE_CURRENT_SOURCE_DIR}/scalarbar.js
  ${CMAKE_CURRENT_SOURCE_DIR}/protocol.js
  ${CMAKE_CURRENT_SOURCE_DIR}/stats.js
  ${CMAKE_CURRENT_SOURCE_DIR}/timeline.js
  ${CMAKE_CURRENT_SOURCE_DIR}/transfer.js
  ${CMAKE_CURRENT_SOURCE_DIR}/urlstate.js
  ${CMAKE_CURRENT_SOURCE_DIR}/video.js)
add_library(warpvis_web STATIC src/WebFiles.cpp)
add_library(warpvis::warpvis_web ALIAS warpvis_web)
target_include_directories(warpvis_web PUBLIC include)
target_link_libraries(warpvis_web PUBLIC warpvis::warpvis_core PRIVATE warpvis::build_options)
warpvis_embed_files(warpvis_web NAMESPACE warpvis::web BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR} FILES ${WARPVIS_WEB_FILES})
