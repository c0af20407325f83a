cmake_minimum_required(VERSION 3.25)
project(heatnet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(HEATNET_WERROR "Treat compiler warnings as errors" OFF)
option(HEATNET_BUILD_TESTS "Build the Catch2 test suite" ON)
option(HEATNET_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
if(HEATNET_WERROR)
  add_compile_options(-Werror)
endif()
if(HEATNET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Vulkan REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

include(cmake/HeatnetShaders.cmake)
add_subdirectory(shaders)

# One library for all layers (gpu, tensor, ops, ...): each layer is a folder under src/.
file(GLOB_RECURSE HEATNET_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(heatnet STATIC ${HEATNET_SOURCES})
target_include_directories(heatnet PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(heatnet PUBLIC HEATNET_VERSION="${PROJECT_VERSION}")
target_link_libraries(heatnet
  PUBLIC Vulkan::Vulkan Threads::Threads
  PRIVATE heatnet_shaders nlohmann_json::nlohmann_json Eigen3::Eigen ${OpenCV_LIBS})

add_subdirectory(apps)

if(HEATNET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
