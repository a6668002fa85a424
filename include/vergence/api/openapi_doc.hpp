// Small builders for the OpenAPI operation objects each route area registers with its routes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace vergence::api::doc {

// {"summary", "tags", "responses": {"200": ...}} with a JSON 200 answer by default.
nlohmann::json operation(const std::string& summary, const std::string& tag,
                         const std::string& ok_content_type = "application/json");
// Adds a JSON request body with this schema.
nlohmann::json& withBody(nlohmann::json& operation, nlohmann::json schema);
// Adds an error response (the contract's {"error","detail"}).
nlohmann::json& withError(nlohmann::json& operation, int status, const std::string& description);
// Adds a path or query parameter.
nlohmann::json& withParameter(nlohmann::json& operation, const std::string& name, const std::string& in,
                              nlohmann::json schema, const std::string& description, bool required = false);

nlohmann::json numberSchema();
nlohmann::json objectSchema(nlohmann::json properties, nlohmann::json required = nlohmann::json::array());

}  // namespace vergence::api::doc
