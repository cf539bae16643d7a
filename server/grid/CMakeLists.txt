warpvis_add_library(warpvis_grid
  SOURCES src/CurvilinearGrid.cpp src/Synthetic.cpp src/RawDataset.cpp src/DemoDataset.cpp src/Plot3d.cpp src/Plot3dDerived.cpp src/Plot3dMeta.cpp src/Plot3dWrite.cpp src/CellQuality.cpp src/ZonePiece.cpp
  PUBLIC_DEPS warpvis::warpvis_core glm::glm
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Readers with their own third-party dependencies live in their own libraries, so a program
# that needs only PLOT3D/raw files does not link libcgns/HDF5 or pugixml.
warpvis_add_library(warpvis_grid_cgns
  SOURCES src/CgnsReader.cpp src/CgnsMotion.cpp src/CgnsInflate.cpp src/CgnsAverage.cpp
  PUBLIC_DEPS warpvis::warpvis_grid
  PRIVATE_DEPS ${CGNS_LIBRARY} ZLIB::ZLIB)
target_include_directories(warpvis_grid_cgns PRIVATE ${CGNS_INCLUDE_DIR})

warpvis_add_library(warpvis_grid_vtk
  SOURCES src/VtsReader.cpp src/VtkBase64.cpp src/VtkDataArray.cpp
  PUBLIC_DEPS warpvis::warpvis_grid
  PRIVATE_DEPS pugixml::pugixml ZLIB::ZLIB)
