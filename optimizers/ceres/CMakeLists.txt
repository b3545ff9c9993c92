# ceres: its optimizers' entries in the optimizers library, the adapter as
# the module deconflict_ceres.so (the only code that links Ceres::ceres).
target_sources(deconflict_optimizers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/catalog.cpp)
deconflict_module(ceres SOURCES module.cpp LIBS Ceres::ceres ${DECONFLICT_MODULE_LIBS})
add_dependencies(deconflict_optimizers deconflict_ceres)
