# rsms_json: JSON for the ground tools (tools/json/json.hpp, nlohmann-json, header-only). Airborne targets never
# link it (cmake/RsmsLayering.cmake).
add_library(rsms_json INTERFACE)
target_include_directories(rsms_json INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(rsms_json INTERFACE nlohmann_json::nlohmann_json)
