#pragma once
/// Plug-ins loaded on first use (Ipopt, MPI): libraries the executable does
/// not link, so a command that needs neither never loads them.
#include <string>
#include <vector>

namespace dribble {

/// The folder of this executable (/proc/self/exe) with its trailing '/';
/// "./" when it cannot be read.
std::string ExecutableDirectory();

/// `symbol` from the first of `paths` that dlopen loads and that defines it
/// (RTLD_NOW | RTLD_LOCAL: the plug-in's own libraries stay out of the
/// global scope). The library is never closed. nullptr when none does, with
/// one line per path tried appended to *errors.
void* LoadPluginSymbol(const std::vector<std::string>& paths, const char* symbol,
                       std::string* errors);

}  // namespace dribble
