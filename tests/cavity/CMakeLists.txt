vtrecon_add_test(test_cavity
  SOURCES
    test_loft.cpp
    test_loft_phantom.cpp
    test_loft_refine.cpp
  LIBS vtrecon_cavity vtrecon_biomech)

vtrecon_add_test(test_boundary
  SOURCES
    test_boundary_gb.cpp
    test_boundary_cf.cpp
    test_boundary_gc.cpp
    test_boundary_los.cpp
    test_boundary_robust.cpp
    test_boundary_sealed.cpp
    test_curve_seal.cpp
  LIBS vtrecon_cavity vtrecon_biomech)

vtrecon_add_test(test_slicing
  SOURCES
    test_slicing.cpp
    test_validate_landmarks.cpp
  LIBS vtrecon_cavity)

# Separate executable: needs the phantom generator (biomech), so a change there cannot block test_boundary.
vtrecon_add_test(test_boundary_phantom
  SOURCES
    test_boundary_phantom.cpp
  LIBS vtrecon_biomech vtrecon_cavity)

# Frame-parallel sequences (TBB): identical results on 1 and 2 threads.
vtrecon_add_test(test_reconstruct_sequence
  SOURCES
    test_reconstruct_sequence.cpp
  LIBS vtrecon_cavity vtrecon_biomech)

# What the reconstruct tool reports, computed in the library (issue 14).
vtrecon_add_test(test_frame_report
  SOURCES test_frame_report.cpp
  LIBS vtrecon_cavity)
