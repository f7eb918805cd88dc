#pragma once
// Sizes and SHA-256 hashes of output files, so that a resumed run can tell complete, intact outputs from missing,
// truncated or altered ones (`vtrecon sequence --resume`).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vtrecon {

struct ManifestEntry {
  std::string file;            // relative to the output folder, generic ('/') separators
  std::uintmax_t size = 0;     // bytes
  std::string sha256;          // lower-case hex
};

// SHA-256 (hex) of a file's bytes. RunError when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);

// SHA-256 (hex) of a byte buffer (e.g. a mesh's face array, to compare connectivity across frames).
std::string sha256_bytes(const void* data, std::size_t bytes);

// The entry of dir/file as it is now. RunError when it is missing or unreadable.
ManifestEntry describe_output(const std::filesystem::path& dir, const std::string& file);

// True when dir/entry.file exists with the entry's size and hash.
bool output_matches(const std::filesystem::path& dir, const ManifestEntry& entry);

nlohmann::json to_json(const ManifestEntry& entry);
// InputError naming `where` for a malformed entry.
ManifestEntry manifest_entry_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace vtrecon
