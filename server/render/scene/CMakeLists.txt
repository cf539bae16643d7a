# nlohmann is public: SceneJson.h includes <nlohmann/json_fwd.hpp>, so its users need the headers.
warpvis_add_library(warpvis_scene
  SOURCES src/Camera.cpp src/TransferFunction.cpp src/Scene.cpp src/SceneJson.cpp src/DefaultScene.cpp src/Surfaces.cpp
  PUBLIC_DEPS warpvis::warpvis_grid warpvis::warpvis_warp glm::glm nlohmann_json::nlohmann_json)
