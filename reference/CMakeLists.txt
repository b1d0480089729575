# reference/: what polyhit is compared against, and the tools around it. The library in
# kernels/ never depends on anything here.

add_library(polyhit_scenes STATIC scenes/scenes.cpp)
target_include_directories(polyhit_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit_scenes PUBLIC polyhit::kernels)
