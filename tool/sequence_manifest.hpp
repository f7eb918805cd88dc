#pragma once
// The resume manifest of `vtrecon sequence`: per stage (surface, volume) and frame, the status, a small summary
// and the size and SHA-256 of every file the frame wrote. Rewritten atomically (temp + rename) after each frame, so a
// run killed at any moment leaves either the previous or the new manifest, never a torn one. A frame whose listed
// files all exist with their sizes and hashes is complete; anything else is redone. Holds no times, so an
// interrupted-and-resumed run writes the same manifest bytes as an uninterrupted one.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vtrecon::tool {

class RunManifest {
 public:
  // `identity`: what determines the outputs (sequence file hash, options); a resume against a manifest of another
  // identity is an InputError.
  RunManifest(std::filesystem::path dir, nlohmann::json identity);

  // Reads DIR/manifest.json for a resume. Returns false when there is none. InputError when it is malformed or its
  // identity differs.
  bool load();

  // The recorded entry of a frame when every file it lists is intact, else nullptr.
  const nlohmann::json* valid_entry(const std::string& stage, int frame) const;

  // Records a frame (hashing `files`, relative to DIR) and rewrites the manifest. `info` is kept as given.
  void record(const std::string& stage, int frame, const std::string& status, const nlohmann::json& info,
              const std::vector<std::string>& files);
  // Records outputs that belong to no frame (time series, plots), under stage "series".
  void record_files(const std::string& key, const std::vector<std::string>& files);

  const nlohmann::json& json() const { return root_; }

 private:
  void write() const;
  std::filesystem::path dir_;
  nlohmann::json root_;
};

std::string frame_key(int frame);  // "0007"

}  // namespace vtrecon::tool
