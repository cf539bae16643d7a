# The browser client, served by warpvisd at /. Plain files, no build step: they are embedded
# into warpvis_web so the daemon serves them from any folder.
set(WARPVIS_WEB_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/status.js
  ${CMAKE_CURRENT_SOURCE_DIR}/style.css)
add_library(warpvis_web STATIC src/WebFiles.cpp)
add_library(warpvis::warpvis_web ALIAS warpvis_web)
target_include_directories(warpvis_web PUBLIC include)
target_link_libraries(warpvis_web PUBLIC warpvis::warpvis_core PRIVATE warpvis::build_options)
warpvis_embed_files(warpvis_web NAMESPACE warpvis::web BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR} FILES ${WARPVIS_WEB_FILES})
