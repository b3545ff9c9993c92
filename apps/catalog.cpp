#include "apps/catalog.hpp"

#include "detectors/catalog.hpp"
#include "generators/families.hpp"
#include "optimizers/registry.hpp"
#include "problems/catalog.hpp"
#include "seeders/catalog.hpp"

namespace deconflict::cli {

std::vector<CatalogSection> full_catalog() {
  return {
      {"optimizers", "optimizers (solve --optimizer)", optimizer_catalog()},
      {"seeders", "seeders (solve --seeder)", seeder_catalog()},
      {"encodings", "encodings (solve --encoding)", encoding_catalog()},
      {"detectors", "detectors (--detector)", detector_catalog()},
      {"families", "scenario families (generate FAMILY, parameters with --set or --uavs/--size/--seed)", family_catalog()},
  };
}

}  // namespace deconflict::cli
