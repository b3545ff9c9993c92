# pagmo: its optimizers' entries in the optimizers library, the adapter as
# the module deconflict_pagmo.so (the only code that links Pagmo::pagmo).
target_sources(deconflict_optimizers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/catalog.cpp)
deconflict_module(pagmo SOURCES module.cpp LIBS Pagmo::pagmo ${DECONFLICT_MODULE_LIBS})
add_dependencies(deconflict_optimizers deconflict_pagmo)
