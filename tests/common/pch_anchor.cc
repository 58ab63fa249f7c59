// Empty: the object library seepfail_sph_test_pch (tests/CMakeLists.txt)
// exists for its precompiled header, which the SPH tests reuse.
