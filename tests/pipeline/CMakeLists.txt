# End-to-end accuracy on phantoms: phantom (biomech) -> reconstruction (cavity) -> acoustics.
vtrecon_add_test(test_pipeline
  SOURCES
    test_reconstruct_phantom.cpp
  LIBS vtrecon_cavity vtrecon_biomech vtrecon_acoustics)

# Mesh-quality regression against the committed baseline (quality_baseline.json).
vtrecon_add_test(test_quality_regression
  SOURCES
    test_quality_regression.cpp
  LIBS vtrecon_cavity vtrecon_biomech)

# Issue 5 on real data: the ArtiSynth Badin meshes (skips without ../shared).
vtrecon_add_test(test_badin
  SOURCES
    test_badin.cpp
  LIBS vtrecon_cavity)

# Issue 15's defect phantoms (gaps, grazing seam, vestibule, open sheet, hole and non-manifold edges, missing wall
# patch) through the pipeline from the two landmarks.
vtrecon_add_test(test_defect_phantoms
  SOURCES
    test_defect_phantoms.cpp
  LIBS vtrecon_cavity vtrecon_biomech)
