# GeographicLib::GeographicLib from Debian's libgeographiclib-dev, which
# ships a library and headers but no CMake package file.
if(NOT TARGET GeographicLib::GeographicLib)
  find_library(DECONFLICT_GEOGRAPHICLIB_LIBRARY NAMES GeographicLib)
  find_path(DECONFLICT_GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp)
  if(NOT DECONFLICT_GEOGRAPHICLIB_LIBRARY OR NOT DECONFLICT_GEOGRAPHICLIB_INCLUDE_DIR)
    message(FATAL_ERROR "GeographicLib not found (Debian: apt-get install libgeographiclib-dev)")
  endif()
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
                        IMPORTED_LOCATION "${DECONFLICT_GEOGRAPHICLIB_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${DECONFLICT_GEOGRAPHICLIB_INCLUDE_DIR}")
endif()
