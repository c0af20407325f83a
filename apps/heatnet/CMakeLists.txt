# The `heatnet` command: main.cpp dispatches to one file per subcommand.
file(GLOB HEATNET_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(heatnet_cli ${HEATNET_CLI_SOURCES})
set_target_properties(heatnet_cli PROPERTIES OUTPUT_NAME heatnet RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(heatnet_cli PRIVATE heatnet CLI11::CLI11 nlohmann_json::nlohmann_json)
