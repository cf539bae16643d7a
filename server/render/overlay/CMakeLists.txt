# What is drawn into a rendered frame after it is read back: the scalar bar (FreeType glyphs of a
# system font; fonts-dejavu-core by default).
warpvis_add_library(warpvis_overlay
  SOURCES src/ScalarBar.cpp src/Glyphs.cpp
  PUBLIC_DEPS warpvis::warpvis_scene warpvis::warpvis_image
  PRIVATE_DEPS Freetype::Freetype)
