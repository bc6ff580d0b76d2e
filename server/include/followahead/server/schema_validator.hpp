#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "followahead/server/problem.hpp"

namespace followahead::server {

/// The JSON Schemas of schemas/, compiled into the binary at build time (so an installed fa-server needs no
/// source tree), parsed once by valijson. validate() is const and thread-safe.
class SchemaValidator {
 public:
  /// Parses every embedded schema. Throws std::runtime_error on a broken schema (a build error, not input).
  SchemaValidator();
  ~SchemaValidator();
  SchemaValidator(const SchemaValidator&) = delete;
  SchemaValidator& operator=(const SchemaValidator&) = delete;

  /// Validates `doc` against schemas/<name> (e.g. "plan-request.schema.json"). Returns the violations,
  /// deepest first, each with the JSON pointer of the offending value; empty when valid. Throws
  /// std::out_of_range for an unknown schema name.
  std::vector<FieldError> validate(const std::string& name, const nlohmann::json& doc) const;

  /// The names of the embedded schemas.
  std::vector<std::string> names() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The text of an embedded schema file (schemas/<name>), or nullptr.
const char* embeddedSchema(const std::string& name);
std::vector<std::string> embeddedSchemaNames();

}  // namespace followahead::server
