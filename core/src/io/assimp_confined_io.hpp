#pragma once
// The IOSystem every Assimp import of Glint uses (mesh_assimp.cpp, scene_import.cpp):
// Assimp opens the asset itself, and other files only where the asset rules of
// glint/io/asset_access.hpp allow (docs/security.md). Internal to core.

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <assimp/DefaultIOSystem.h>

#include "glint/io/asset_access.hpp"

namespace glint::detail {

// Every file Assimp opens on the asset's behalf: the asset itself, or a regular file the
// asset rules allow (checkAssetOpen). Refusals are kept for the error message.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
public:
    ConfinedIOSystem(std::filesystem::path asset, AssetAccess access, std::vector<std::string>& refusals)
        : asset_(std::move(asset)), access_(std::move(access)), refusals_(refusals) {}

    bool Exists(const char* path) const override {
        if (path == nullptr) return false;
        const std::string p = unglued(path);
        return !checkAssetOpen(asset_, p, access_) && DefaultIOSystem::Exists(p.c_str());
    }
    Assimp::IOStream* Open(const char* request, const char* mode) override {
        if (request == nullptr || mode == nullptr) return nullptr;
        const std::string unglue = unglued(request);
        const char* path = unglue.c_str();
        if (std::strpbrk(mode, "wa+") != nullptr) {
            refusals_.push_back(std::string("Assimp tried to open '") + path + "' for writing");
            return nullptr;
        }
        if (auto why = checkAssetOpen(asset_, path, access_)) {
            refusals_.push_back("the file " + *why);
            return nullptr;
        }
        return DefaultIOSystem::Open(path, mode);
    }

private:
    // Assimp's glTF reader opens a buffer as the asset's folder + "/" + its URI, also when
    // the URI is an absolute path ("assets//shared/x.bin"): such a path is the absolute one
    // the pre-scan checked (asset_scan.cpp), confined like any other.
    std::string unglued(const char* path) const {
        const std::string p(path);
        const std::string dir = asset_.parent_path().string();
        if (!dir.empty() && p.size() > dir.size() + 2 && p.compare(0, dir.size(), dir) == 0 && p[dir.size()] == '/' &&
            p[dir.size() + 1] == '/')
            return p.substr(dir.size() + 1);
        return p;
    }

    std::filesystem::path asset_;
    AssetAccess access_;
    std::vector<std::string>& refusals_;
};

}  // namespace glint::detail
