#include "sequence_manifest.hpp"

#include <cstdio>
#include <fstream>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/output_manifest.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::tool {

namespace fs = std::filesystem;

std::string frame_key(int frame) {
  char b[16];
  std::snprintf(b, sizeof b, "%04d", frame);
  return b;
}

RunManifest::RunManifest(fs::path dir, nlohmann::json identity) : dir_(std::move(dir)) {
  root_ = {{"format", "vtrecon-sequence-manifest"}, {"version", 1}, {"identity", std::move(identity)},
           {"stages", nlohmann::json::object()}};
}

bool RunManifest::load() {
  const fs::path file = dir_ / "manifest.json";
  std::ifstream in(file);
  if (!in) return false;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON (" + e.what() + "); remove it to start over");
  }
  if (!j.is_object() || !j.contains("identity") || !j.contains("stages") || !j["stages"].is_object())
    throw InputError(file.string() + ": found no \"identity\"/\"stages\", expected a vtrecon sequence manifest");
  if (j["identity"] != root_["identity"])
    throw InputError(file.string() + ": written for another sequence or other options (identity " +
                     j["identity"].dump().substr(0, 120) + "), expected " + root_["identity"].dump().substr(0, 120) +
                     "; run without --resume to start over");
  root_["stages"] = j["stages"];
  return true;
}

const nlohmann::json* RunManifest::valid_entry(const std::string& stage, int frame) const {
  const auto& st = root_["stages"];
  if (!st.contains(stage) || !st[stage].contains(frame_key(frame))) return nullptr;
  const nlohmann::json& e = st[stage][frame_key(frame)];
  try {
    for (const auto& f : e.at("files"))
      if (!output_matches(dir_, manifest_entry_from_json(f, "manifest.json"))) return nullptr;
  } catch (const std::exception&) {
    return nullptr;
  }
  return &e;
}

void RunManifest::record(const std::string& stage, int frame, const std::string& status, const nlohmann::json& info,
                         const std::vector<std::string>& files) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : files) list.push_back(to_json(describe_output(dir_, f)));
  root_["stages"][stage][frame_key(frame)] = {{"status", status}, {"info", info}, {"files", list}};
  write();
}

void RunManifest::record_files(const std::string& key, const std::vector<std::string>& files) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : files) list.push_back(to_json(describe_output(dir_, f)));
  root_["stages"]["series"][key] = {{"files", list}};
  write();
}

void RunManifest::write() const {
  const std::string text = root_.dump(1) + "\n";
  write_file_atomic(dir_ / "manifest.json", [&](std::ostream& o) { o << text; });
}

}  // namespace vtrecon::tool
