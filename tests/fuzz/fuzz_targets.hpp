#pragma once
// One function per fuzz target: what a single input goes through. Shared by the libFuzzer harnesses
// (fuzz_<target>.cpp, scripts/fuzz.sh) and the normal test suite (tests/robustness/test_fuzz_regressions.cpp),
// which replays the seed corpora and every finding kept in tests/fuzz/regressions/<target>/.
// Only vtrecon::Error may escape (the library's contract, error.hpp); anything else -- another exception type,
// a crash, a sanitizer report, a huge allocation (-rss_limit_mb, -malloc_limit_mb) -- is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include <vtrecon/acoustics/area_function.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/fem_io.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>
#include <vtrecon/mesh/scene_io.hpp>

namespace vtrecon::fuzz {

// The readers take paths: each input is written to a file of the right extension in a per-process folder under
// /dev/shm (memory) and read back by the real reader.
inline std::filesystem::path scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    std::filesystem::path d = std::filesystem::path(base) / ("vtrecon_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = scratch_dir() / name;
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);  // a test may have removed it
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

// Our OBJ reader (load_mesh on ".obj": parse, weld, finite check).
inline void fuzz_obj(const uint8_t* data, size_t size) { load_mesh(write_input("input.obj", data, size)); }

// Our PLY reader (ascii, binary little and big endian, face labels).
inline void fuzz_ply(const uint8_t* data, size_t size) { load_mesh(write_input("input.ply", data, size)); }

// The assimp path of load_mesh: the first byte picks the extension (even: STL, binary or ASCII; odd: OFF).
inline void fuzz_assimp(const uint8_t* data, size_t size) {
  if (size < 1) return;
  load_mesh(write_input(data[0] & 1 ? "input.off" : "input.stl", data + 1, size - 1));
}

// Scene JSON: the whole validation without meshes, then load_scene against a one-triangle "m.obj" beside it.
inline void fuzz_scene(const uint8_t* data, size_t size) {
  static const bool mesh_written = [] {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    write_input("m.obj", reinterpret_cast<const uint8_t*>(tri.data()), tri.size());
    return true;
  }();
  (void)mesh_written;
  const auto p = write_input("scene.json", data, size);
  read_scene_description(p);
  load_scene(p);
}

// FEM node + element files, split at the first NUL byte, then the outer-surface extraction.
inline void fuzz_fem(const char* element_name, const uint8_t* data, size_t size) {
  const uint8_t* sep = size ? static_cast<const uint8_t*>(std::memchr(data, 0, size)) : nullptr;
  const size_t n = sep ? static_cast<size_t>(sep - data) : size;
  const auto node = write_input("m.node", data, n);
  const auto elem = write_input(element_name, sep ? sep + 1 : data + n, sep ? size - n - 1 : 0);
  extract_fem_surface(read_fem(node, elem));
}
inline void fuzz_fem_ansys(const uint8_t* data, size_t size) { fuzz_fem("m.elem", data, size); }
inline void fuzz_fem_tetgen(const uint8_t* data, size_t size) { fuzz_fem("m.ele", data, size); }

// Gmsh MSH 2.2 / 4.1 ASCII (read_tet_mesh, what `vtrecon quality` reads).
inline void fuzz_msh(const uint8_t* data, size_t size) { read_tet_mesh(write_input("input.msh", data, size)); }

// Area-function CSV (both headers), then the resampling every consumer applies.
inline void fuzz_area_function(const uint8_t* data, size_t size) {
  acoustics::resample_area_function(acoustics::read_area_function_csv(write_input("input.csv", data, size)), 44);
}

using Target = void (*)(const uint8_t*, size_t);
inline const std::map<std::string, Target>& targets() {
  static const std::map<std::string, Target> t = {
      {"obj", fuzz_obj}, {"ply", fuzz_ply}, {"assimp", fuzz_assimp}, {"scene", fuzz_scene},
      {"fem_ansys", fuzz_fem_ansys}, {"fem_tetgen", fuzz_fem_tetgen}, {"msh", fuzz_msh},
      {"area_function", fuzz_area_function}};
  return t;
}

}  // namespace vtrecon::fuzz
