// Shared libraries loaded at run time, of two kinds:
//   - modules: the adapters of outside libraries, built with the project
//     (deconflict_pagmo.so, deconflict_ceres.so and deconflict_nlopt.so
//     hold the pagmo2, Ceres and NLopt adapters, deconflict_mpi.so the MPI
//     transport of study/mpi.hpp). Their catalogue entries are in this
//     library, so `list` and the checks of names and parameters never load
//     them; a module is loaded the first time one of its optimizers is made
//     (MPI's: under an MPI launcher), and a program that never makes one
//     never pays for loading and initialising the outside library;
//   - plugins: a user's shared library exporting
//         extern "C" void deconflict_register();
//     which calls register_optimizer() / register_seeder(). Once loaded, its
//     optimizers and seeders are seen by `list`, --optimizer, chains and
//     studies like the built-in ones. The CLI loads the files named in
//     DECONFLICT_PLUGINS (separated by ':') and by --plugin FILE.
// Both resolve the deconflict functions they call against the program that
// loads them (which links this library), never a copy of their own: an
// executable linking it is linked with --export-dynamic for that (the
// CMake targets add it), a shared library hosting it (the Python module)
// has its symbols made global before the first load. Libraries stay loaded
// for the rest of the process: the registered factories point into them.
#pragma once

#include <string>
#include <vector>

namespace deconflict {

// The module deconflict_NAME.so, loaded once: from DECONFLICT_MODULE_DIR
// when that is set, else from the folders add_module_dir() named, else next
// to the program or library that holds this code (its ../lib/deconflict,
// the layout of both the build tree and an install), else through the
// program's run path (a program built against the installed package), else
// the configured install and build folders. InputError, one line, when it
// is missing or does not load.
void* load_module(const std::string& name);

// A folder of modules for load_module() to search first: where a host
// installed outside that layout keeps them (the Python package installed by
// pip has them in its deconflict/modules/).
void add_module_dir(const std::string& dir);

// The address of `symbol` in module NAME (loaded if need be); InputError when
// the module lacks it.
void* module_symbol(const std::string& name, const char* symbol);

// A typed module function, e.g. module_function<MakeFn>("pagmo", "deconflict_pagmo_make").
template <class Function>
Function* module_function(const std::string& name, const char* symbol) {
  return reinterpret_cast<Function*>(module_symbol(name, symbol));
}

// Loads the plugin at `path` and runs its deconflict_register(); a file
// already loaded is not loaded again. InputError, naming the file, when it
// does not load, lacks the entry point, or its registration is refused.
void load_plugin(const std::string& path);

// The plugins named in `list`, separated by ':' (empty entries skipped).
void load_plugins(const std::string& list);

// The plugins named in the environment variable DECONFLICT_PLUGINS, if set.
void load_plugins_from_environment();

// The file each loaded module was loaded from, by module name.
std::vector<std::string> loaded_modules();

}  // namespace deconflict
