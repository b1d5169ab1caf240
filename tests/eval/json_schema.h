// A small JSON Schema validator for the tests: the keywords eval/report.schema.json uses
// (type, enum, required, properties, additionalProperties, items, allOf, $ref to #/$defs/...,
// minimum, maximum, exclusiveMinimum). Returns the first violation as "path: what", or "".
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace vwc::eval::testing {

class SchemaValidator {
 public:
  explicit SchemaValidator(nlohmann::json root) : root_(std::move(root)) {}

  std::string Validate(const nlohmann::ordered_json& instance) const {
    return Check(nlohmann::json(instance), root_, "$");
  }

 private:
  static bool HasType(const nlohmann::json& x, const std::string& type) {
    if (type == "object") return x.is_object();
    if (type == "array") return x.is_array();
    if (type == "string") return x.is_string();
    if (type == "boolean") return x.is_boolean();
    if (type == "null") return x.is_null();
    if (type == "integer") return x.is_number_integer();
    if (type == "number") return x.is_number();
    return false;
  }

  const nlohmann::json& Resolve(const nlohmann::json& schema) const {
    if (!schema.contains("$ref")) return schema;
    const std::string ref = schema["$ref"];
    const std::string prefix = "#/$defs/";
    return root_.at("$defs").at(ref.substr(prefix.size()));
  }

  std::string CheckType(const nlohmann::json& x, const nlohmann::json& s,
                        const std::string& at) const {
    if (!s.contains("type")) return "";
    const nlohmann::json types =
        s["type"].is_array() ? s["type"] : nlohmann::json::array({s["type"]});
    for (const auto& t : types)
      if (HasType(x, t.get<std::string>())) return "";
    return at + ": expected type " + s["type"].dump() + ", got " + x.dump().substr(0, 60);
  }

  std::string CheckNumber(const nlohmann::json& x, const nlohmann::json& s,
                          const std::string& at) const {
    if (!x.is_number()) return "";
    const double v = x.get<double>();
    if (s.contains("minimum") && v < s["minimum"].get<double>()) return at + ": below minimum";
    if (s.contains("maximum") && v > s["maximum"].get<double>()) return at + ": above maximum";
    if (s.contains("exclusiveMinimum") && v <= s["exclusiveMinimum"].get<double>())
      return at + ": not above exclusiveMinimum";
    return "";
  }

  std::string CheckObject(const nlohmann::json& x, const nlohmann::json& s,
                          const std::string& at) const {
    if (!x.is_object()) return "";
    if (s.contains("required"))
      for (const auto& key : s["required"])
        if (!x.contains(key.get<std::string>())) return at + ": missing " + key.get<std::string>();
    for (const auto& [key, value] : x.items()) {
      const std::string here = at + "." + key;
      if (s.contains("properties") && s["properties"].contains(key)) {
        if (std::string e = Check(value, s["properties"][key], here); !e.empty()) return e;
      } else if (s.contains("additionalProperties")) {
        const nlohmann::json& extra = s["additionalProperties"];
        if (extra.is_boolean() && !extra.get<bool>()) return here + ": not allowed";
        if (extra.is_object())
          if (std::string e = Check(value, extra, here); !e.empty()) return e;
      }
    }
    return "";
  }

  std::string Check(const nlohmann::json& x, const nlohmann::json& schema,
                    const std::string& at) const {
    const nlohmann::json& s = Resolve(schema);
    if (s.contains("allOf"))
      for (const auto& sub : s["allOf"])
        if (std::string e = Check(x, sub, at); !e.empty()) return e;
    if (std::string e = CheckType(x, s, at); !e.empty()) return e;
    if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), x) == s["enum"].end())
      return at + ": not one of " + s["enum"].dump();
    if (std::string e = CheckNumber(x, s, at); !e.empty()) return e;
    if (std::string e = CheckObject(x, s, at); !e.empty()) return e;
    if (x.is_array() && s.contains("items"))
      for (std::size_t i = 0; i < x.size(); ++i)
        if (std::string e = Check(x[i], s["items"], at + "[" + std::to_string(i) + "]"); !e.empty())
          return e;
    return "";
  }

  nlohmann::json root_;
};

}  // namespace vwc::eval::testing
