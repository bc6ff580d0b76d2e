// The only translation unit that includes valijson (it costs ~12 s to compile).
#include "followahead/server/schema_validator.hpp"

#include <map>
#include <stdexcept>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace followahead::server {

const std::map<std::string, const char*>& embeddedSchemaTable();  // generated: embedded_schemas.cpp

const char* embeddedSchema(const std::string& name) {
  const auto& table = embeddedSchemaTable();
  auto it = table.find(name);
  return it == table.end() ? nullptr : it->second;
}

std::vector<std::string> embeddedSchemaNames() {
  std::vector<std::string> names;
  for (const auto& [name, text] : embeddedSchemaTable()) names.push_back(name);
  return names;
}

namespace {

// valijson hands fetchDoc the $ref's document part exactly as written ("common.schema.json"); resolve it
// against the embedded table (the schemas all live in one folder).
const nlohmann::json* fetchEmbedded(const std::string& uri) {
  std::string name = uri;
  if (auto slash = name.find_last_of('/'); slash != std::string::npos) name = name.substr(slash + 1);
  const char* text = embeddedSchema(name);
  if (text == nullptr) return nullptr;
  return new nlohmann::json(nlohmann::json::parse(text));
}

void freeEmbedded(const nlohmann::json* doc) { delete doc; }

// valijson's context {"<root>", "[human]", "[history]", "[0]"} -> "/human/history/0".
std::string pointerOf(const std::vector<std::string>& context) {
  std::string out;
  for (const auto& part : context) {
    if (part == "<root>") continue;
    std::string token = part;
    if (token.size() >= 2 && token.front() == '[' && token.back() == ']')
      token = token.substr(1, token.size() - 2);
    if (token.size() >= 2 && token.front() == '"' && token.back() == '"')
      token = token.substr(1, token.size() - 2);
    out += '/';
    for (char c : token) {
      if (c == '~')
        out += "~0";
      else if (c == '/')
        out += "~1";
      else
        out += c;
    }
  }
  return out;
}

}  // namespace

struct SchemaValidator::Impl {
  std::map<std::string, std::unique_ptr<valijson::Schema>> schemas;
};

SchemaValidator::SchemaValidator() : impl_(std::make_unique<Impl>()) {
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  for (const auto& [name, text] : embeddedSchemaTable()) {
    try {
      const nlohmann::json doc = nlohmann::json::parse(text);
      auto schema = std::make_unique<valijson::Schema>();
      valijson::adapters::NlohmannJsonAdapter adapter(doc);
      parser.populateSchema(adapter, *schema, fetchEmbedded, freeEmbedded);
      impl_->schemas.emplace(name, std::move(schema));
    } catch (const std::exception& e) {
      throw std::runtime_error("schema " + name + ": " + e.what());
    }
  }
}

SchemaValidator::~SchemaValidator() = default;

std::vector<FieldError> SchemaValidator::validate(const std::string& name, const nlohmann::json& doc) const {
  const auto it = impl_->schemas.find(name);
  if (it == impl_->schemas.end()) throw std::out_of_range("no embedded schema " + name);
  // valijson compiles each "pattern" into a std::regex cached inside its Validator, which is not thread-safe:
  // one per thread keeps the cache (a fresh Validator per call made the map-id regex 90% of the 43 us it
  // took to validate a plan request).
  thread_local valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::adapters::NlohmannJsonAdapter adapter(doc);
  std::vector<FieldError> errors;
  // Fast path: without a results object valijson keeps no per-property context strings (several times
  // faster); only an invalid document is validated again to collect the errors.
  if (validator.validate(*it->second, adapter, nullptr)) return errors;
  valijson::ValidationResults results;
  validator.validate(*it->second, adapter, &results);
  // valijson reports the innermost failure first, then one summary line per enclosing schema; keep the
  // innermost message per pointer, deepest pointers first.
  valijson::ValidationResults::Error error;
  std::map<std::string, std::string> seen;
  std::vector<std::string> order;
  while (results.popError(error)) {
    std::string pointer = pointerOf(error.context);
    if (seen.count(pointer)) continue;
    seen.emplace(pointer, error.description);
    order.push_back(pointer);
  }
  for (const auto& p : order) errors.push_back({p, seen[p]});
  std::stable_sort(errors.begin(), errors.end(), [](const FieldError& a, const FieldError& b) {
    return a.pointer.size() > b.pointer.size();
  });
  return errors;
}

std::vector<std::string> SchemaValidator::names() const {
  std::vector<std::string> out;
  for (const auto& [name, schema] : impl_->schemas) out.push_back(name);
  return out;
}

}  // namespace followahead::server
