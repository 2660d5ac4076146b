#include "agmap/pipeline/outputs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

#include "agmap/error.h"

namespace agmap {

namespace fs = std::filesystem;

OutputFiles::~OutputFiles() {
  if (committed_) return;
  for (const auto& p : written_) {
    std::error_code ec;
    fs::remove(p, ec);
  }
  for (auto it = made_folders_.rbegin(); it != made_folders_.rend(); ++it) {
    std::error_code ec;
    fs::remove(*it, ec);  // only if empty: another writer may have put something there
  }
}

void OutputFiles::make_folders(const std::string& path) {
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && !fs::is_directory(*it))
      throw Error(path + ": cannot make the folder " + it->string() +
                  (ec ? ": " + ec.message() : std::string()));
    made_folders_.push_back(it->string());
  }
}

void OutputFiles::write_text(const std::string& path, const std::string& text) {
  if (path == "-") {  // stdout: printed by commit(), so that a failed bake prints none of it
    stdout_text_ += text;
    return;
  }
  const fs::path target(path);
  make_folders(path);
  const fs::path tmp = target.string() + ".agmap-tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot be written");
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(path + ": writing failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot be written: " + ec.message());
  }
  written_.push_back(path);
}

void OutputFiles::write_with(const std::string& path,
                             const std::function<void(const std::string&)>& writer) {
  make_folders(path);
  writer(path);
  written_.push_back(path);
}

std::vector<std::string> OutputFiles::commit() {
  committed_ = true;
  if (!stdout_text_.empty())
    std::fwrite(stdout_text_.data(), 1, stdout_text_.size(), stdout), std::fflush(stdout);
  return written_;
}

namespace {
void append_value(std::string& out, double u, double unreached) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g\n", std::isfinite(u) ? u : unreached);
  out += buf;
}
}  // namespace

std::string dump_values_text(const std::vector<double>& values, double unreached) {
  std::string out;
  out.reserve(values.size() * 12);
  for (double u : values) append_value(out, u, unreached);
  return out;
}

std::string dump_values_text(const Asset& asset,
                             const std::vector<std::vector<double>>& welded_values,
                             double unreached) {
  std::string out;
  out.reserve(static_cast<size_t>(asset.input_vertex_count) * 12);
  for (size_t m = 0; m < asset.meshes.size(); ++m)
    for (int w : asset.meshes[m].welded_of_input)
      append_value(out, w >= 0 ? welded_values[m][w] : unreached, unreached);
  return out;
}

}  // namespace agmap
