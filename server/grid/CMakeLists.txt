warpvis_add_library(warpvis_grid
  SOURCES src/CurvilinearGrid.cpp src/Synthetic.cpp src/RawDataset.cpp src/DemoDataset.cpp src/Plot3d.cpp src/Plot3dDerived.cpp src/Plot3dMeta.cpp src/CellQuality.cpp
  PUBLIC_DEPS warpvis::warpvis_core glm::glm
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
