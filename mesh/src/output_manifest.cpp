#include <vtrecon/mesh/output_manifest.hpp>

#include <openssl/evp.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace fs = std::filesystem;

namespace {

std::string hex(const unsigned char* md, unsigned n) {
  std::string h;
  char b[3];
  for (unsigned i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", md[i]);
    h += b;
  }
  return h;
}

}  // namespace

std::string sha256_bytes(const void* data, std::size_t bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int n = 0;
  if (EVP_Digest(data, bytes, md.data(), &n, EVP_sha256(), nullptr) != 1) throw RunError("sha256: digest failed");
  return hex(md.data(), n);
}

std::string sha256_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RunError(file.string() + ": cannot open for reading (hashing)");
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw RunError("sha256: cannot initialise");
  std::array<char, 1 << 16> buf{};
  while (in) {
    in.read(buf.data(), buf.size());
    if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw RunError(file.string() + ": read error (hashing)");
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx.get(), md.data(), &n);
  return hex(md.data(), n);
}

ManifestEntry describe_output(const fs::path& dir, const std::string& file) {
  const fs::path p = dir / file;
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) throw RunError(p.string() + ": output missing (" + ec.message() + ")");
  return {fs::path(file).generic_string(), size, sha256_file(p)};
}

bool output_matches(const fs::path& dir, const ManifestEntry& e) {
  const fs::path p = dir / e.file;
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec || size != e.size) return false;
  try {
    return sha256_file(p) == e.sha256;
  } catch (const RunError&) {
    return false;
  }
}

nlohmann::json to_json(const ManifestEntry& e) { return {{"file", e.file}, {"bytes", e.size}, {"sha256", e.sha256}}; }

ManifestEntry manifest_entry_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("file") || !j["file"].is_string() || !j.contains("bytes") ||
      !j["bytes"].is_number_unsigned() || !j.contains("sha256") || !j["sha256"].is_string())
    throw InputError(where + ": found " + j.dump().substr(0, 80) +
                     ", expected {\"file\": string, \"bytes\": unsigned, \"sha256\": hex string}");
  return {j["file"].get<std::string>(), j["bytes"].get<std::uintmax_t>(), j["sha256"].get<std::string>()};
}

}  // namespace vtrecon
