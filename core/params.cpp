#include "core/params.hpp"

#include "core/error.hpp"
#include "core/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace deconflict {

namespace {

// The parameters' names for a "(known: ...)", "none" when there are none.
std::string known_params(const std::vector<ParamSpec>& specs) {
  const std::string names = joined_names(specs);
  return names.empty() ? "none" : names;
}

}  // namespace

ParamValues::ParamValues(std::vector<ParamSpec> specs, std::map<std::string, double> values, const std::string& owner)
    : specs_(std::move(specs)), values_(std::move(values)) {
  for (const auto& [name, value] : values_) check_param(owner, spec(name, owner), value);
}

const ParamSpec& ParamValues::spec(const std::string& name, const std::string& owner) const {
  for (const ParamSpec& s : specs_)
    if (s.name == name) return s;
  throw InputError("unknown parameter '" + (owner.empty() ? name : owner + "." + name) +
                   "' (known: " + known_params(specs_) + ")");
}

double ParamValues::get(const std::string& name) const {
  const ParamSpec& s = spec(name, "");
  const auto it = values_.find(name);
  return it == values_.end() ? s.default_value : it->second;
}

long long ParamValues::get_int(const std::string& name) const { return std::llround(get(name)); }

ParamSpec choice_param(std::string name, std::vector<std::string> names, int default_index, std::string doc) {
  const double last = static_cast<double>(names.size()) - 1.0;
  return ParamSpec{std::move(name), static_cast<double>(default_index), 0.0, last, std::move(doc), true, std::move(names)};
}

ParamSpec open_choice_param(std::string name, std::function<std::vector<std::string>()> source, std::string doc) {
  // No bound of its own: the names known when a value is checked are.
  ParamSpec spec{std::move(name), 0.0, 0.0, 1e9, std::move(doc), true};
  spec.choice_source = std::move(source);
  return spec;
}

bool is_choice(const ParamSpec& spec) { return !spec.choices.empty() || spec.choice_source; }

std::vector<std::string> choice_names(const ParamSpec& spec) {
  return spec.choice_source ? spec.choice_source() : spec.choices;
}

void check_param(const std::string& owner, const ParamSpec& spec, double value) {
  const std::string who = owner.empty() ? spec.name : owner + "." + spec.name;
  if (!std::isfinite(value)) throw InputError("parameter " + who + ": value must be a finite number");
  if (is_choice(spec)) {
    const std::vector<std::string> names = choice_names(spec);
    if (value != std::floor(value) || value < 0 || value >= static_cast<double>(names.size()))
      throw InputError("parameter " + who + " = " + format_number(value) + " is none of " + joined_names(names) +
                       " (nor their indices 0-" + std::to_string(names.size() - 1) + ")");
  }
  if (value < spec.min || value > spec.max)
    throw InputError("parameter " + who + " = " + format_number(value) + " is out of range [" +
                     format_number(spec.min) + ", " + format_number(spec.max) + "]");
  if (spec.integer && value != std::floor(value))
    throw InputError("parameter " + who + " = " + format_number(value) + " must be a whole number");
}

std::optional<double> finite_number(const std::string& raw) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(raw, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != raw.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::pair<std::string, std::string> split_assignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("'" + text + "' is not KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::pair<std::string, double> parse_assignment(const std::string& text) {
  const auto [key, raw] = split_assignment(text);
  const std::optional<double> value = finite_number(raw);
  if (!value) throw InputError("value of " + key + " is not a finite number: '" + raw + "'");
  return {key, *value};
}

double choice_index(const std::vector<std::string>& names, const std::string& who, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end())
    throw InputError("value of " + who + " is none of its choices: '" + name + "' (known: " + joined_names(names) +
                     ")");
  return static_cast<double>(it - names.begin());
}

double param_value(const ParamSpec& spec, const std::string& owner, const std::string& text) {
  if (const std::optional<double> value = finite_number(text)) return *value;
  const std::string who = owner.empty() ? spec.name : owner + "." + spec.name;
  if (!is_choice(spec)) throw InputError("value of " + who + " is not a finite number: '" + text + "'");
  return choice_index(choice_names(spec), who, text);
}

std::string param_text(const ParamSpec& spec, double value) {
  if (is_choice(spec) && value >= 0 && value == std::floor(value)) {
    const std::vector<std::string> names = choice_names(spec);
    if (value < static_cast<double>(names.size())) return names[static_cast<std::size_t>(value)];
  }
  return format_number(value);
}

const ParamSpec* find_param(const std::vector<ComponentInfo>& catalog, const std::string& name,
                            const std::string& key) {
  for (const ComponentInfo& info : catalog)
    if (info.name == name)
      for (const ParamSpec& p : info.params)
        if (p.name == key) return &p;
  return nullptr;
}

const ComponentInfo& component_of(const std::vector<ComponentInfo>& catalog, const std::string& kind,
                                  const std::string& name) {
  for (const ComponentInfo& info : catalog)
    if (info.name == name) return info;
  throw InputError("unknown " + kind + " '" + name + "' (known: " + joined_names(catalog) + ")");
}

ParamValues params_of(const std::vector<ComponentInfo>& catalog, const std::string& kind, const std::string& name,
                      const std::map<std::string, double>& values) {
  return ParamValues(component_of(catalog, kind, name).params, values, name);
}

ParamValues checked_params(const ComponentInfo& info, const std::string& kind,
                           const std::map<std::string, double>& values) {
  for (const auto& [key, value] : values) {
    const auto spec = std::find_if(info.params.begin(), info.params.end(),
                                   [&key = key](const ParamSpec& p) { return p.name == key; });
    if (spec == info.params.end())
      throw InputError(kind + " '" + info.name + "' has no parameter '" + key + "' (known: " +
                       known_params(info.params) + ")");
    check_param(info.name, *spec, value);
  }
  return ParamValues(info.params, values);
}

const std::map<std::string, double>& params_for(const ComponentParams& params, const std::string& component) {
  static const std::map<std::string, double> kNone;
  const auto it = params.find(component);
  return it == params.end() ? kNone : it->second;
}

}  // namespace deconflict
