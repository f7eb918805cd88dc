#pragma once
// The ArtiSynth hex tongue files in ../shared (tests call VTRECON_REQUIRE_SHARED() first).
#include <vtrecon/biomech/tongue_model.hpp>

#include "test_paths.hpp"

inline vtrecon::TongueModelFiles badin_tongue_files() {
  vtrecon::TongueModelFiles f;
  f.directory = vtrecon::test::shared_dir() / "meshes" / "artisynth-fem";
  f.surface = vtrecon::test::shared_dir() / "meshes" / "artisynth-badin" / "tongue.obj";
  return f;
}
