// The bake's texture stage: each mesh's map rasterised in UV space (the input's TEXCOORD_k, or a
// UV atlas agmap makes when there is none or it overlaps), with gutters, written as a texture
// file, a colour-mapped preview, and/or an image embedded in the output glTF.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/io/asset.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/settings.h"

namespace agmap {

// True when the settings ask for a texture, a preview or an embedded texture.
bool wants_texture(const BakeSettings& settings);

// Throws agmap::Error naming the file on a texture extension other than .exr, .png, .tif, .tiff,
// a preview not ending in .png, a texture size outside 1..16384, or a negative padding or set.
void check_texture_settings(const BakeSettings& settings);

// One texture per mesh: mesh 0 writes PATH itself, mesh m > 0 PATH with "_<m>" before the
// extension (out/duck.png, out/duck_1.png, ...).
std::string texture_path(const std::string& path, int mesh);

// Overlaps of the input UVs smaller than this (in units of the unit square) are rounding, such as
// a sliver folded at a seam, and do not make agmap build an atlas.
constexpr double kIgnoredUVOverlapArea = 1e-6;

// In: settings, the asset, per mesh the map on its welded vertices (non-finite: unreached).
// Does, per mesh: picks the UVs (TEXCOORD_<uv_set> on every triangle primitive, inside the unit
// square and without overlap above kIgnoredUVOverlapArea; else uv_atlas, written as
// outputs.meshes[m].new_uv_set with the first TEXCOORD index no primitive uses), rasterises the
// map, adds --padding gutters, writes --texture and --preview through `files` (removed if the bake
// fails), and with --embed-texture adds a PNG of the texture and a preview material to
// outputs.textures.
// Out: a JSON array, one object per mesh (uv_set, uv_source, overlap, atlas figures, range,
// files), also stored (without folders) in write_options.extras["textures"].
nlohmann::json bake_textures(const BakeSettings& settings, const Asset& asset,
                             const std::vector<std::vector<double>>& distances,
                             AssetOutputs& outputs, WriteOptions& write_options,
                             OutputFiles& files);

}  // namespace agmap
