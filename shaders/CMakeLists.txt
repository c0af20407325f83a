# Every shader family keeps its variants in shaders/<family>/shaders.cmake.
file(GLOB families CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/shaders.cmake)
list(SORT families)
foreach(f IN LISTS families)
  include(${f})
endforeach()
heatnet_write_shader_registry(heatnet_shaders)
