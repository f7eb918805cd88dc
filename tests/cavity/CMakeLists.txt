vtrecon_add_test(test_cavity
  SOURCES
    test_loft.cpp
  LIBS vtrecon_cavity)

vtrecon_add_test(test_boundary
  SOURCES
    test_boundary_gb.cpp
    test_boundary_cf.cpp
    test_boundary_gc.cpp
    test_boundary_los.cpp
    test_boundary_robust.cpp
  LIBS vtrecon_cavity)

vtrecon_add_test(test_slicing
  SOURCES
    test_slicing.cpp
  LIBS vtrecon_cavity)
