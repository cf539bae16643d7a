# One view of every input format: zones, named fields, time steps (Dataset), and the one place
# that decides a file's format from its name.
warpvis_add_library(warpvis_dataset
  SOURCES src/Dataset.cpp src/RawSource.cpp src/Plot3dSource.cpp src/VtkSource.cpp src/CgnsSource.cpp
  PUBLIC_DEPS warpvis::warpvis_grid
  PRIVATE_DEPS warpvis::warpvis_grid_vtk warpvis::warpvis_grid_cgns)
