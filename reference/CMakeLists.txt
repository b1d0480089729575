# reference/: what polyhit is compared against, and the tools around it. The library in
# kernels/ never depends on anything here.

add_library(polyhit_scenes STATIC scenes/scenes.cpp)
target_include_directories(polyhit_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit_scenes PUBLIC polyhit::kernels)

add_library(polyhit_io STATIC io/obj.cpp io/float_csv.cpp io/points_csv.cpp io/rays_csv.cpp)
target_include_directories(polyhit_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit_io PUBLIC polyhit_scenes)


add_library(polyhit_embree STATIC embree/embree_scene.cpp)
target_include_directories(polyhit_embree PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit_embree PUBLIC polyhit_scenes PRIVATE embree)

add_library(polyhit_exact STATIC exact/oracle.cpp exact/side_of_mesh.cpp)
target_include_directories(polyhit_exact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit_exact PUBLIC polyhit::kernels PRIVATE CGAL::CGAL)

add_library(polyhit_fuzz STATIC fuzz/judging.cpp fuzz/workloads.cpp fuzz/fuzz.cpp fuzz/replay.cpp)
target_include_directories(polyhit_fuzz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit_fuzz PUBLIC polyhit_embree polyhit_exact polyhit_io PRIVATE nlohmann_json::nlohmann_json
                      $<BUILD_INTERFACE:xsimd> Threads::Threads)

add_library(polyhit_sweep STATIC sweep/points.cpp sweep/sweep.cpp)
target_include_directories(polyhit_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit_sweep PUBLIC polyhit_fuzz PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:xsimd>)

add_executable(polyhit cli/main.cpp cli/scene_soups.cpp cli/inside.cpp cli/trace.cpp cli/info.cpp cli/demo.cpp cli/fuzz.cpp cli/sweep.cpp)
target_link_libraries(polyhit PRIVATE polyhit_io polyhit_fuzz polyhit_sweep CLI11::CLI11)
