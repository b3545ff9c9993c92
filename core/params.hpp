// Typed, documented parameters of a component (optimizer, seeder, detector,
// encoding, scenario family): what `deconflict list` prints and what
// `--set NAME.KEY=VALUE` is checked against. A ParamSpec is a description; a
// ParamValues holds the values actually set, always checked against specs.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace deconflict {

struct ParamSpec {
  std::string name;
  double default_value = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::string doc;
  bool integer = false;
  // A named choice: the value is the index of one of these names (integer,
  // min 0, max the last index), written and read by name.
  std::vector<std::string> choices = {};
  // A named choice whose names are known only when asked (every optimizer
  // registered by then, plugins' and Python's too): when set, its names are
  // what it returns, and `choices` is unused. The names it returns keep
  // their places (new ones only come after), so an index read once stays
  // the same name.
  std::function<std::vector<std::string>()> choice_source = {};
};

// A named choice among `names`, the first `default_index`.
ParamSpec choice_param(std::string name, std::vector<std::string> names, int default_index, std::string doc);
// A named choice among the names `source` gives when asked, the first the default.
ParamSpec open_choice_param(std::string name, std::function<std::vector<std::string>()> source, std::string doc);

// Whether spec is a named choice, and its names (choice_source's, when it has one).
bool is_choice(const ParamSpec& spec);
std::vector<std::string> choice_names(const ParamSpec& spec);

// Values by name; get() falls back to the spec's default.
class ParamValues {
 public:
  ParamValues() = default;
  // Checks every value; owner prefixes the names in error messages.
  ParamValues(std::vector<ParamSpec> specs, std::map<std::string, double> values, const std::string& owner = "");

  // The value of name: the one set, else the default. InputError for a name
  // that has no spec.
  double get(const std::string& name) const;
  long long get_int(const std::string& name) const;
  const std::vector<ParamSpec>& specs() const { return specs_; }
  const std::map<std::string, double>& values() const { return values_; }

 private:
  const ParamSpec& spec(const std::string& name, const std::string& owner) const;
  std::vector<ParamSpec> specs_;
  std::map<std::string, double> values_;
};

// "A, B, C": the names of items (strings, or anything with a `name` member:
// specs, components, families), for the "(known: ...)" of error messages.
template <class Named>
std::string joined_names(const std::vector<Named>& items) {
  std::string out;
  for (const Named& item : items) {
    out += out.empty() ? "" : ", ";
    if constexpr (std::is_convertible_v<const Named&, const std::string&>)
      out += item;
    else
      out += item.name;
  }
  return out;
}

// Checks value against spec (range, integrality); InputError naming owner,
// the parameter, the value and the allowed range otherwise.
void check_param(const std::string& owner, const ParamSpec& spec, double value);

// The whole of `text` read as a finite number, if it is one.
std::optional<double> finite_number(const std::string& text);
// Splits "KEY=VALUE" into its two texts; InputError when either is empty.
std::pair<std::string, std::string> split_assignment(const std::string& text);
// Parses "KEY=VALUE" (value a finite number); InputError otherwise.
std::pair<std::string, double> parse_assignment(const std::string& text);

// The index of `name` among a named choice's `names`; InputError naming
// `who` (OWNER.PARAMETER) and the names when it is none of them.
double choice_index(const std::vector<std::string>& names, const std::string& who, const std::string& name);

// The value `text` gives `spec`: a number, or for a named choice one of its
// names; InputError naming owner.NAME (and the names) otherwise.
double param_value(const ParamSpec& spec, const std::string& owner, const std::string& text);
// A value of spec as written: the name for a named choice, else the number.
std::string param_text(const ParamSpec& spec, double value);

// Parameter values by component name: {"pso": {"swarm": 40}, "chain": {"share": 0.7}}.
using ComponentParams = std::map<std::string, std::map<std::string, double>>;

// The values given for `component` (empty when none are).
const std::map<std::string, double>& params_for(const ComponentParams& params, const std::string& component);

// Description of a named component for `deconflict list`.
struct ComponentInfo {
  std::string name;
  std::string doc;
  std::vector<ParamSpec> params;
};

// The parameter `key` of the component `name` of `catalog`, or null.
const ParamSpec* find_param(const std::vector<ComponentInfo>& catalog, const std::string& name, const std::string& key);

// The entry called `name` of `catalog` (a reference into it); InputError
// "unknown KIND 'NAME' (known: A, B, ...)", KIND being "optimizer", "seeder",
// ..., when there is none.
const ComponentInfo& component_of(const std::vector<ComponentInfo>& catalog, const std::string& kind,
                                  const std::string& name);

// The checked values of component `name` of `catalog`; InputError naming the
// kind ("optimizer", "seeder", ...) and the known names when there is no such
// component, or naming the parameter when a value is unknown or out of range.
ParamValues params_of(const std::vector<ComponentInfo>& catalog, const std::string& kind, const std::string& name,
                      const std::map<std::string, double>& values);

// values checked against info's parameters, for a factory (make_seeder,
// make_detector) that may be handed values built against other specs:
// InputError "KIND 'NAME' has no parameter 'KEY' (known: ...)" for a key that
// is none of info's parameters, check_param's for a value out of range.
ParamValues checked_params(const ComponentInfo& info, const std::string& kind,
                           const std::map<std::string, double>& values);

}  // namespace deconflict
