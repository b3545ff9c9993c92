# nlopt: its optimizers' entries in the optimizers library, the adapter as
# the module deconflict_nlopt.so (the only code that links NLopt::nlopt).
target_sources(deconflict_optimizers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/catalog.cpp)
deconflict_module(nlopt SOURCES module.cpp LIBS NLopt::nlopt ${DECONFLICT_MODULE_LIBS})
add_dependencies(deconflict_optimizers deconflict_nlopt)
