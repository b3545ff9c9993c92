deconflict_library(geo DEPS deconflict_core GeographicLib::GeographicLib)
