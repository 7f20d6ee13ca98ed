#include "glint/ui/preview/gl_driver_pin.hpp"

#include <cstring>
#include <string>
#include <vector>

#include <dlfcn.h>
#include <link.h>

namespace glint::ui {

void keepGlDriversLoaded() {
    std::vector<std::string> paths;
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void* data) -> int {
            const char* name = info->dlpi_name;
            if (name && (std::strstr(name, "/dri/") || std::strstr(name, "libgallium") || std::strstr(name, "libLLVM") ||
                         std::strstr(name, "libGLX_mesa") || std::strstr(name, "libglapi")))
                static_cast<std::vector<std::string>*>(data)->emplace_back(name);
            return 0;
        },
        &paths);
    // RTLD_NOLOAD: only libraries already loaded; RTLD_NODELETE: never unmapped.
    for (const std::string& p : paths) (void)dlopen(p.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

}  // namespace glint::ui
