#pragma once
/// Loads config/field.yaml into a FieldModel. Every key is required and checked
/// (control/model/yaml_checks.hpp): unknown, duplicate or missing keys, values that are not
/// numbers or out of range, and dimensions that contradict each other are errors naming the file,
/// the line, the key and the fix. Configure time only (allocates, throws std::runtime_error).
#include <string>

#include "control/world/field_model.hpp"

namespace capstep::control {

/// Reads and checks `path`.
FieldModel load_field_model(const std::string& path);
/// Same from text; `file` names it in messages.
FieldModel field_model_from_string(const std::string& text, const std::string& file);

}  // namespace capstep::control
