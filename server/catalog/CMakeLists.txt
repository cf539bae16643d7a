# The datasets a daemon serves: discovered under a data root (or named by a catalog file there),
# each with a unique URL-safe name, and the one check that turns a client's name into a path.
warpvis_add_library(warpvis_catalog
  SOURCES src/Catalog.cpp src/Listing.cpp
  PUBLIC_DEPS warpvis::warpvis_dataset nlohmann_json::nlohmann_json
  PRIVATE_DEPS pugixml::pugixml)
