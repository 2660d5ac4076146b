// A bake's fingerprint: a hash of agmap's version, the bytes of every file of the input asset
// (the .gltf and the buffers and images it names) and the settings. Each output records it in
// its extras, so that a batch run can skip a job whose output is up to date.
#pragma once
#include <string>

#include "agmap/pipeline/settings.h"

namespace agmap {

// 32 hex digits. Throws agmap::Error when the input cannot be read.
std::string bake_fingerprint(const BakeSettings& settings);

// The fingerprint stored in a glTF/GLB that agmap wrote, or "" when there is none (no such file,
// not agmap's, unreadable).
std::string stored_fingerprint(const std::string& gltf_path);

}  // namespace agmap
