// The side files of a bake (value dumps, reports, curve JSON, textures) and the rule that a
// failed bake leaves none of them behind.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "agmap/io/asset.h"

namespace agmap {

// Collects the files one bake writes. Each is written atomically (a temporary file beside it,
// then a rename), its missing parent folders made first, as build tools and Blender do; if the
// bake fails before commit(), the destructor removes them all, and the folders it made.
// The path "-" of write_text means stdout: the text is held and printed by commit().
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();
  void write_text(const std::string& path, const std::string& text);
  // For writers that are atomic themselves (write_asset, texture writers): call and record.
  void write_with(const std::string& path, const std::function<void(const std::string&)>& writer);
  std::vector<std::string> commit();

 private:
  void make_folders(const std::string& path);
  std::vector<std::string> written_;
  std::vector<std::string> made_folders_;  // outermost first
  std::string stdout_text_;
  bool committed_ = false;
};

// `--dump-values`: one line per input vertex in the input numbering, %.9g, `unreached` (%.9g: -1,
// or nan) where no source reaches (non-finite values, and vertices on no triangle).
std::string dump_values_text(const Asset& asset,
                             const std::vector<std::vector<double>>& welded_values,
                             double unreached);
// The same for values already in input order (a point cloud's points).
std::string dump_values_text(const std::vector<double>& values, double unreached);

}  // namespace agmap
