// `agmap batch --cache DIR`: a content-addressed store of finished bakes, keyed by the bake
// fingerprint (pipeline/fingerprint.h: input bytes, settings, agmap's build), shared by the
// shards of a farm and by later batches. A job whose fingerprint is stored gets the stored files
// copied to its outputs instead of a bake.
//
// Layout: DIR/<first two hex digits>/<fingerprint>/ holds entry.json (the files, by their path
// relative to the output's folder, their sizes, and the bake's report) and the files as 0, 1, ...
// An entry is built in DIR/.staging/ and renamed into place in one step, so a reader on a shared
// file system sees a whole entry or none, and two shards adding the same entry cannot mix files.
// A staging folder left by an adder that died (its process gone on this host, or a day old) is
// removed by the next add.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agmap/pipeline/settings.h"

namespace agmap {

struct CacheRestore {
  nlohmann::json report;             // the stored bake's report, its settings now this job's
  std::vector<std::string> written;  // the files copied, output last
};

// Copies the entry of `fingerprint` to the outputs of `settings` (each file written atomically,
// missing folders made). nullopt when the cache has no whole entry for it (an entry with a
// missing or truncated file counts as none). Throws agmap::Error naming the file when an output
// cannot be written; then none of this job's outputs is left behind.
std::optional<CacheRestore> restore_from_cache(const std::string& cache_dir,
                                               const std::string& fingerprint,
                                               const BakeSettings& settings);

// Adds a finished bake: `written` as BakeResult::written lists it (a .gltf's buffers and images
// are found from its URIs), the report path left out and the report stored in entry.json. Does
// nothing when a whole entry is there already. Throws agmap::Error naming the cache and the problem
// (folder not writable, disk full); the outputs themselves are never touched.
void add_to_cache(const std::string& cache_dir, const std::string& fingerprint,
                  const BakeSettings& settings, const std::vector<std::string>& written,
                  const nlohmann::json& report);

}  // namespace agmap
