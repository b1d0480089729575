# Every dependency comes from a Debian 12 package; cmake/install-deps.sh installs them.

find_package(xsimd CONFIG REQUIRED)
# Debian's xsimd export lists xtl as a link library, and xtl is not installed:
# without this every link fails with "cannot find -lxtl". xsimd is header-only.
set_property(TARGET xsimd PROPERTY INTERFACE_LINK_LIBRARIES "")

find_package(Threads REQUIRED)
# The BVH of Model::embree, and the reference the tools compare against.
find_package(embree 3 CONFIG REQUIRED)

if(POLYHIT_BUILD_TOOLS OR POLYHIT_BUILD_TESTS)
  find_package(CGAL CONFIG REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3 CONFIG REQUIRED)
endif()
if(POLYHIT_BUILD_TOOLS)
  find_package(benchmark CONFIG REQUIRED)
endif()
if(POLYHIT_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
