#include "solver/catalog.hpp"

#include "detectors/catalog.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/catalog.hpp"

namespace deconflict {

std::vector<CatalogSection> full_catalog() {
  return {
      {"optimizers", "optimizers (solve --optimizer)", optimizer_catalog()},
      {"seeders", "seeders (solve --seeder)", seeder_catalog()},
      {"encodings", "encodings (solve --encoding)", encoding_catalog()},
      {"detectors", "detectors (--detector)", detector_catalog()},
      {"families", "scenario families (generate FAMILY, parameters with --set or --uavs/--size/--seed)", family_catalog()},
  };
}

std::optional<ParamSpec> find_component_param(const std::string& component, const std::string& param) {
  for (const CatalogSection& section : full_catalog())
    if (const ParamSpec* spec = find_param(section.items, component, param)) return *spec;
  return std::nullopt;
}

double component_param_value(const std::string& component, const std::string& param, const std::string& text) {
  if (const std::optional<double> value = finite_number(text)) return *value;
  for (const CatalogSection& section : full_catalog())
    if (const ParamSpec* spec = find_param(section.items, component, param); spec && is_choice(*spec))
      return param_value(*spec, component, text);
  ParamSpec plain;
  plain.name = param;
  return param_value(plain, component, text);  // the error for a number
}

}  // namespace deconflict
