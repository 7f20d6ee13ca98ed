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
// asset rules allow (checkAssetOpen). Refusals are kept for the error message. `readAs`
// (optional) is another name the asset is opened under: a .vrm is handed to Assimp as
// "NAME.vrm.glb", the extension its glTF reader accepts.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
public:
    ConfinedIOSystem(std::filesystem::path asset, AssetAccess access, std::vector<std::string>& refusals,
                     std::filesystem::path readAs = {})
        : asset_(std::move(asset)), access_(std::move(access)), refusals_(refusals), readAs_(std::move(readAs)) {}

    bool Exists(const char* path) const override {
        if (path != nullptr && !readAs_.empty() && readAs_ != asset_ && readAs_ == std::filesystem::path(path))
            return DefaultIOSystem::Exists(asset_.string().c_str());
        return path != nullptr && !checkAssetOpen(asset_, path, access_) && DefaultIOSystem::Exists(path);
    }
    Assimp::IOStream* Open(const char* path, const char* mode) override {
        if (path == nullptr || mode == nullptr) return nullptr;
        if (!readAs_.empty() && readAs_ != asset_ && readAs_ == std::filesystem::path(path)) {
            if (std::strpbrk(mode, "wa+") != nullptr) return nullptr;
            return DefaultIOSystem::Open(asset_.string().c_str(), mode);
        }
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
    std::filesystem::path asset_;
    AssetAccess access_;
    std::vector<std::string>& refusals_;
    std::filesystem::path readAs_;
};

}  // namespace glint::detail
