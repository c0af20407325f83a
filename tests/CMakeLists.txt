# One Catch2 executable per layer folder (tests/<layer>/*.cpp -> test_<layer>); every test
# case is its own ctest entry. tests/support holds the shared main and helpers.
find_package(Catch2 2 REQUIRED)
# Reference data (state-dict listings, class maps) shipped with the project in reference/.
set(HEATNET_SHARED_DIR "${CMAKE_SOURCE_DIR}" CACHE PATH "Folder holding reference/")
include(Catch)

file(GLOB HEATNET_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(heatnet_test_support STATIC ${HEATNET_TEST_SUPPORT})
target_link_libraries(heatnet_test_support PUBLIC heatnet Catch2::Catch2)
target_include_directories(heatnet_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

file(GLOB layers LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS layers)
  get_filename_component(layer ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR layer STREQUAL "support")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  # ctest names are CMake lists: a ';' in a test name would split it into names that match nothing.
  foreach(src IN LISTS sources)
    file(STRINGS ${src} bad REGEX "TEST_CASE\\(\"[^\"]*;")
    if(bad)
      message(FATAL_ERROR "${src}: a TEST_CASE name contains ';', which ctest cannot run: ${bad}")
    endif()
  endforeach()
  add_executable(test_${layer} ${sources})
  target_link_libraries(test_${layer} PRIVATE heatnet_test_support nlohmann_json::nlohmann_json)
  # Command-line tests run the real executable.
  target_compile_definitions(test_${layer} PRIVATE HEATNET_CLI="$<TARGET_FILE:heatnet_cli>"
                             HEATNET_SHARED_DIR="${HEATNET_SHARED_DIR}" HEATNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(test_${layer} heatnet_cli)
  catch_discover_tests(test_${layer}
    TEST_PREFIX "${layer}: "
    PROPERTIES ENVIRONMENT "HEATNET_VALIDATE=1;HEATNET_POISON=1;MESA_SHADER_CACHE_DISABLE=true"
               TIMEOUT 600)
endforeach()
