// OpenAPI operation builders.
#include "vergence/api/openapi_doc.hpp"

namespace vergence::api::doc {

using nlohmann::json;

json operation(const std::string& summary, const std::string& tag, const std::string& ok_content_type) {
  json content = json::object();
  content[ok_content_type] = json::object();
  return {{"summary", summary}, {"tags", {tag}},
          {"responses", {{"200", {{"description", "OK"}, {"content", content}}}}}};
}

json& withBody(json& op, json schema) {
  op["requestBody"] = {{"required", true}, {"content", {{"application/json", {{"schema", std::move(schema)}}}}}};
  withError(op, 400, "bad body or value (named in detail)");
  withError(op, 413, "body too large");
  return op;
}

json& withError(json& op, int status, const std::string& description) {
  op["responses"][std::to_string(status)] = {
      {"description", description},
      {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Error"}}}}}}}};
  return op;
}

json& withParameter(json& op, const std::string& name, const std::string& in, json schema,
                    const std::string& description, bool required) {
  op["parameters"].push_back({{"name", name}, {"in", in}, {"required", required || in == "path"},
                              {"description", description}, {"schema", std::move(schema)}});
  return op;
}

json numberSchema() { return {{"type", "number"}}; }

json objectSchema(json properties, json required) {
  json schema = {{"type", "object"}, {"properties", std::move(properties)}};
  if (!required.empty()) schema["required"] = std::move(required);
  return schema;
}

}  // namespace vergence::api::doc
