// A bake's fingerprint: a hash of agmap's version and build identity, the bytes of every file of
// the input asset (the .gltf and the buffers and images it names) and the settings. Each output
// records it in its extras, so that a batch run can skip a job whose output is up to date, and
// `batch --cache` stores finished outputs under it. It does not depend on where the input and the
// outputs are: the same asset baked with the same settings into another folder (another shard's
// machine, a second checkout) has the same fingerprint and the same output bytes, so a cache entry
// is valid for it.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/pipeline/settings.h"

namespace agmap {

// The settings as the fingerprint sees them: the input and output as file names, every other
// path relative to the output's folder, no report path (where the report goes changes no output).
nlohmann::json location_free_settings(const BakeSettings& settings);
// The identity of this build (cmake/build_id.cmake): "git:<commit>", "git:<commit>-dirty.<hash>"
// or "src:<hash of the sources>".
const char* build_id();
// "agmap 0.1.0 (git:...)": what --version prints and asset.generator says.
std::string version_line();

// 32 hex digits. Throws agmap::Error when the input cannot be read.
std::string bake_fingerprint(const BakeSettings& settings);

// The buffer and image files a .gltf names by URI (data: URIs left out) that exist; nothing for
// other files.
std::vector<std::string> gltf_external_files(const std::string& gltf_path);

// The fingerprint stored in a glTF/GLB that agmap wrote, or "" when there is none (no such file,
// not agmap's, unreadable).
std::string stored_fingerprint(const std::string& gltf_path);

// What a batch checks besides the output's fingerprint before it skips a job, as these files
// carry none: the first file of the bake of `settings` that is missing or cut short, or "" when
// all are whole. A GLB shorter than its header's length, a .gltf's buffers shorter than their
// byteLength and its images, each mesh's texture and preview (the meshes the output's
// asset.extras.agmap.textures lists), the value dump, the report and the curve JSON.
std::string missing_output_file(const BakeSettings& settings);

}  // namespace agmap
