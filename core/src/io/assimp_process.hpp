#pragma once
// Assimp's mesh readers run in a child process of their own (docs/meshes.md, "Hostile
// files"; docs/security.md). Fuzzing found Assimp 5.2's Collada, DirectX and MD2 readers
// dereferencing NULL or wild pointers within a few thousand mutations of a small valid
// file, in places no pre-scan can rule out; so the import is forked off, with limits on
// its address space and CPU time, and what it read comes back through a pipe. A crash, a
// limit reached or an exception there is this file's InputError here; Glint's own
// process never runs Assimp's mesh readers. Internal to core (mesh_assimp.cpp).

#include <filesystem>
#include <functional>

#include "glint/io/mesh.hpp"

namespace glint::detail {

// The limits of the reading process: CPU seconds, and address space beyond what the
// process already has (not applied under AddressSanitizer, which maps its shadow memory).
struct ChildLimits {
    double cpuSeconds = 0;
    std::uint64_t extraAddressBytes = 0;
};

// What a reading process of a file of `fileBytes` bytes may use: 60 CPU seconds plus one
// a MiB, and max(2 GiB, 32 x the file's size) of address space.
ChildLimits assimpChildLimits(std::uintmax_t fileBytes);

// Runs `read` in a forked child under `limits` and returns the MeshData it returned; an
// InputError it threw is rethrown here as it was; a crash (a signal), a limit reached or
// any other end becomes an InputError naming `file`. RuntimeFailure when no child can be
// started.
MeshData readMeshInChildProcess(const std::filesystem::path& file, const ChildLimits& limits,
                                const std::function<MeshData()>& read);

}  // namespace glint::detail
